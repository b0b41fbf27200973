#include <gtest/gtest.h>

#include <numbers>

#include "steercal/quantity.hpp"

namespace steercal::cli {
namespace {

TEST(Quantity, UnitsConvertToSi) {
  EXPECT_DOUBLE_EQ(parseQuantity("--rack", "0.01", Dimension::Length), 0.01);
  EXPECT_DOUBLE_EQ(parseQuantity("--rack", "10mm", Dimension::Length), 0.01);
  EXPECT_DOUBLE_EQ(parseQuantity("--rack", "-6mm", Dimension::Length), -0.006);
  EXPECT_DOUBLE_EQ(parseQuantity("--rack", "+0.5m", Dimension::Length), 0.5);
  EXPECT_DOUBLE_EQ(parseQuantity("--roll", "-6deg", Dimension::Angle), -6 * std::numbers::pi / 180);
  EXPECT_DOUBLE_EQ(parseQuantity("--roll", "0.1rad", Dimension::Angle), 0.1);
}

// A limit typed in mm must be the same double as the same limit read from a mm vehicle file.
TEST(Quantity, MillimetresConvertLikeTheVehicleReader) {
  for (double mm : {59.5, 74.5, 80.0, 0.1, 123.4}) {
    const std::string text = std::to_string(mm) + "mm";
    EXPECT_EQ(parseQuantity("--rack", text, Dimension::Length),
              std::stod(std::to_string(mm)) / 1000.0)
        << text;
  }
}

TEST(Quantity, BadInputNamesTheOptionTheTextAndWhatWasExpected) {
  auto message = [](std::string_view text, Dimension d) {
    try {
      parseQuantity("--rack", text, d);
    } catch (const QuantityError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("10deg", Dimension::Length),
            "--rack '10deg': unit 'deg' is the wrong kind; expected a length: a number in metres, "
            "or with a unit mm or m");
  EXPECT_NE(message("ten", Dimension::Length).find("--rack 'ten': expected a length"),
            std::string::npos);
  EXPECT_NE(message("10 mm", Dimension::Length).find("unknown unit ' mm'"), std::string::npos);
  EXPECT_NE(message("inf", Dimension::Length).find("finite"), std::string::npos);
  EXPECT_NE(message("nan", Dimension::Length).find("finite"), std::string::npos);
}

TEST(Quantity, Ranges) {
  const SweepAxis roll = parseRange("--roll", "-6deg:6deg:5", Dimension::Angle);
  EXPECT_DOUBLE_EQ(roll.min, -6 * std::numbers::pi / 180);
  EXPECT_DOUBLE_EQ(roll.max, 6 * std::numbers::pi / 180);
  EXPECT_EQ(roll.count, 5);
  EXPECT_DOUBLE_EQ(roll.value(2), 0.0);
  const SweepAxis single = parseRange("--rack", "5mm", Dimension::Length);
  EXPECT_EQ(single.count, 1);
  EXPECT_DOUBLE_EQ(single.min, 0.005);
  EXPECT_THROW(parseRange("--rack", "1:2", Dimension::Length), QuantityError);
  EXPECT_THROW(parseRange("--rack", "1:2:1", Dimension::Length), QuantityError);
  EXPECT_THROW(parseRange("--rack", "2:1:5", Dimension::Length), QuantityError);
  EXPECT_THROW(parseRange("--rack", "0:1:2.5", Dimension::Length), QuantityError);
}

}  // namespace
}  // namespace steercal::cli
