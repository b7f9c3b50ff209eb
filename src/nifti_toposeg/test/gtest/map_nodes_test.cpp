#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "nifti_toposeg/map_nodes.h"

using nifti_toposeg::GridView;
using nifti_toposeg::MapNodeGridder;
using nifti_toposeg::NodeGrid;
using nifti_toposeg::NodeGridParams;

namespace {

GridView view(const std::vector<std::int8_t>& cells, int width, int height, double res, double ox = 0.0,
              double oy = 0.0) {
  GridView v;
  v.width = width;
  v.height = height;
  v.resolution = res;
  v.origin_x = ox;
  v.origin_y = oy;
  v.data = cells.data();
  return v;
}

}  // namespace

TEST(MapNodeGridder, CountsCellsPerNodeAndFlagsFreeNodes) {
  // 4 x 4 cells of 0.25 m, 0.5 m nodes: 2 x 2 nodes. Row 0 is the bottom row (+y up).
  const std::vector<std::int8_t> cells = {
      0,  0,  100, -1,   //
      0,  0,  100, -1,   //
      -1, -1, 0,   100,  //
      -1, 0,  0,   0};
  MapNodeGridder gridder{NodeGridParams()};
  NodeGrid g;
  ASSERT_EQ(gridder.update(view(cells, 4, 4, 0.25, 1.0, 2.0), &g), "");
  EXPECT_EQ(g.cells_per_node, 2);
  EXPECT_EQ(g.rows, 2);
  EXPECT_EQ(g.cols, 2);
  EXPECT_EQ(g.counts[g.index(0, 0)].free, 4);
  EXPECT_TRUE(g.free[g.index(0, 0)]);
  EXPECT_EQ(g.counts[g.index(0, 1)].occupied, 2);
  EXPECT_EQ(g.counts[g.index(0, 1)].unknown, 2);
  EXPECT_FALSE(g.free[g.index(0, 1)]);
  EXPECT_EQ(g.counts[g.index(1, 0)].free, 1);
  EXPECT_FALSE(g.free[g.index(1, 0)]);                  // 1 of 4 free
  EXPECT_TRUE(g.free[g.index(1, 1)]);                   // 3 of 4 free
  EXPECT_FLOAT_EQ(g.free_fraction[g.index(1, 1)], 0.75f);
  EXPECT_DOUBLE_EQ(g.centre_x[g.index(1, 1)], 1.75);
  EXPECT_DOUBLE_EQ(g.centre_y[g.index(1, 1)], 2.75);
  EXPECT_DOUBLE_EQ(g.free_area, 0.5);
  EXPECT_DOUBLE_EQ(g.updated_free_area, 0.5);  // everything is new
}

TEST(MapNodeGridder, ReportsOnlyChangedNodesAndKeepsTheLatticeWhenTheMapGrows) {
  std::vector<std::int8_t> cells(4 * 4, 0);
  MapNodeGridder gridder{NodeGridParams()};
  NodeGrid g;
  ASSERT_EQ(gridder.update(view(cells, 4, 4, 0.25), &g), "");
  ASSERT_EQ(gridder.update(view(cells, 4, 4, 0.25), &g), "");
  for (auto u : g.updated) EXPECT_FALSE(u);
  EXPECT_DOUBLE_EQ(g.updated_free_area, 0.0);

  cells[0] = 100;  // one cell of node (0, 0) becomes a wall: the node changes but stays free
  ASSERT_EQ(gridder.update(view(cells, 4, 4, 0.25), &g), "");
  EXPECT_TRUE(g.updated[g.index(0, 0)]);
  EXPECT_FALSE(g.updated[g.index(1, 1)]);
  EXPECT_DOUBLE_EQ(g.updated_free_area, 0.25);

  // The map grows by one cell to the west (-x): 5 columns, origin one cell further left. Node borders stay
  // on the lattice, so a new node column (-1) holds the new cells and the old nodes are unchanged.
  std::vector<std::int8_t> grown(5 * 4, 0);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) grown[r * 5 + c + 1] = cells[r * 4 + c];
  }
  ASSERT_EQ(gridder.update(view(grown, 5, 4, 0.25, -0.25, 0.0), &g), "");
  EXPECT_EQ(g.first_col, -1);
  EXPECT_EQ(g.cols, 3);
  EXPECT_EQ(g.counts[g.index(0, 0)].cells, 2);  // half a node of map on its east side
  EXPECT_TRUE(g.updated[g.index(0, 0)]);
  EXPECT_FALSE(g.updated[g.index(0, 1)]);
  EXPECT_FALSE(g.updated[g.index(1, 2)]);
  EXPECT_DOUBLE_EQ(g.centre_x[g.index(0, 0)], -0.125);
}

TEST(MapNodeGridder, OffLatticeOriginReanchorsAndBadGridsAreRejected) {
  std::vector<std::int8_t> cells(3 * 2, 0);
  MapNodeGridder gridder{NodeGridParams()};
  NodeGrid g;
  ASSERT_EQ(gridder.update(view(cells, 3, 2, 0.25), &g), "");
  ASSERT_EQ(gridder.update(view(cells, 3, 2, 0.25, 0.1, 0.0), &g), "");  // 0.4 cell off the lattice
  for (auto u : g.updated) EXPECT_TRUE(u);

  std::vector<std::int8_t> bad = cells;
  bad[2] = 101;
  EXPECT_NE(gridder.update(view(bad, 3, 2, 0.25), &g), "");
  EXPECT_NE(gridder.update(view(cells, 3, 2, std::nan("")), &g), "");
  EXPECT_NE(gridder.update(view(cells, 3, 2, 0.0), &g), "");
  GridView no_data = view(cells, 3, 2, 0.25);
  no_data.data = nullptr;
  EXPECT_NE(gridder.update(no_data, &g), "");
  // Rejections leave the history alone: the same grid as the last accepted one shows no change.
  ASSERT_EQ(gridder.update(view(cells, 3, 2, 0.25, 0.1, 0.0), &g), "");
  for (auto u : g.updated) EXPECT_FALSE(u);
}

TEST(MapNodeGridder, OneRowAndEmptyGridsWork) {
  std::vector<std::int8_t> row(7, 0);
  MapNodeGridder gridder{NodeGridParams()};
  NodeGrid g;
  ASSERT_EQ(gridder.update(view(row, 7, 1, 0.25), &g), "");
  EXPECT_EQ(g.rows, 1);
  EXPECT_EQ(g.cols, 4);
  EXPECT_EQ(g.counts[g.index(0, 3)].cells, 1);
  EXPECT_TRUE(g.free[g.index(0, 3)]);
  ASSERT_EQ(gridder.update(view({}, 0, 0, 0.25), &g), "");
  EXPECT_EQ(g.rows * g.cols, 0);
  EXPECT_DOUBLE_EQ(g.updated_free_area, 1.0);  // the four free nodes of 0.25 m^2 are gone
  NodeGridParams p;
  p.min_free_fraction = 0.0;
  EXPECT_NE(p.validate(), "");
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
