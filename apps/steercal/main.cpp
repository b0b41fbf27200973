#include "steercal/commands.hpp"

int main(int argc, char** argv) {
  return steercal::cli::runCommandLine(argc, argv);
}
