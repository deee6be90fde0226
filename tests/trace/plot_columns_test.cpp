// What greenwave-trace plot tells its script about each column (tools/trace/plot_command.hpp):
// the DBC unit for the y label and the value table for the y ticks, in the decode CSV's order.
#include <gtest/gtest.h>

#include "tools/trace/plot_command.hpp"

namespace {

TEST(PlotColumns, UnitsAndValueTablesFromTheDbc) {
  gw::tools::FrameFilter f;
  f.messages = {"VehicleState", "SpatLight0"};
  f.signals = {"Speed", "Position", "Phase"};
  const auto cols = gw::tools::plot_columns(f);
  ASSERT_EQ(cols.size(), 3u);
  EXPECT_EQ(cols[0].name, "VehicleState.Speed");
  EXPECT_EQ(cols[0].unit, "m/s");
  EXPECT_TRUE(cols[0].names.empty());
  EXPECT_EQ(cols[1].name, "VehicleState.Position");
  EXPECT_EQ(cols[1].unit, "m");
  EXPECT_EQ(cols[2].name, "SpatLight0.Phase");
  EXPECT_EQ(cols[2].unit, "");
  EXPECT_EQ(gw::tools::plot_columns_json(cols),
            "{\"VehicleState.Speed\":{\"unit\":\"m/s\",\"values\":[]},\"VehicleState.Position\":{\"unit\":\"m\",\"values\":[]},"
            "\"SpatLight0.Phase\":{\"unit\":\"\",\"values\":[[0,\"Red\"],[1,\"Green\"],[2,\"Yellow\"],[3,\"Dark\"]]}}\n");
}

}  // namespace
