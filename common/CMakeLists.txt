add_library(steercal_common
  src/atomic_file.cpp
  src/sha256.cpp
)
target_include_directories(steercal_common PUBLIC include ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(steercal_common PRIVATE steercal_warnings OpenSSL::Crypto)
