#include <gtest/gtest.h>

#include <cmath>

#include "nifti_sim/world_model.h"

using nifti_sim::ObjectBox;
using nifti_sim::ObjectClass;
using nifti_sim::WorldModel;

namespace {

// 20 x 10 m room at 0.05 m/pixel with 0.5 m thick walls on all sides.
WorldModel room() {
  const int cols = 400, rows = 200, wall = 10;
  std::vector<std::uint8_t> cells(cols * rows, 0);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (r < wall || c < wall || r >= rows - wall || c >= cols - wall) cells[r * cols + c] = 1;
    }
  }
  return WorldModel(cells, cols, rows, 0.05, 0.0, 0.0, 0.0);
}

ObjectBox car(double x, double y, double yaw) {
  ObjectBox box;
  box.object_class = ObjectClass::kCar;
  box.x = x;
  box.y = y;
  box.yaw = yaw;
  box.length = 4.3;
  box.width = 1.8;
  box.height = 1.5;
  box.color = {200, 20, 20};
  return box;
}

}  // namespace

TEST(WorldModel, RangeToWallsMatchesGeometry) {
  const WorldModel w = room();
  EXPECT_NEAR(w.castRay(5.0, 5.0, 0.0, 30.0).distance, 14.5, 1e-9);          // east wall inner face x = 19.5
  EXPECT_NEAR(w.castRay(5.0, 5.0, M_PI, 30.0).distance, 4.5, 1e-9);          // west wall inner face x = 0.5
  EXPECT_NEAR(w.castRay(5.0, 5.0, M_PI / 2, 30.0).distance, 4.5, 1e-9);      // north wall y = 9.5
  EXPECT_NEAR(w.castRay(5.0, 5.0, M_PI / 4, 30.0).distance, 4.5 * std::sqrt(2.0), 1e-9);
  EXPECT_TRUE(std::isinf(w.castRay(5.0, 5.0, 0.0, 10.0).distance));         // beyond max range
}

TEST(WorldModel, OriginAndYawTransformTheGrid) {
  std::vector<std::uint8_t> cells(400 * 200, 0);
  for (int r = 0; r < 200; ++r) cells[r * 400 + 399] = 1;  // a wall along the right image edge
  const WorldModel shifted(cells, 400, 200, 0.05, 10.0, -3.0, M_PI / 2);
  // With yaw pi/2 the image's x axis points along world +y: the wall lies at world y = -3 + 19.95.
  EXPECT_NEAR(shifted.castRay(5.0, 0.0, M_PI / 2, 30.0).distance, 16.95, 1e-9);
  EXPECT_TRUE(shifted.isWallAt(5.0, 16.97));
  EXPECT_FALSE(shifted.isWallAt(5.0, 16.9));
}

TEST(WorldModel, ObjectsOccludeWalls) {
  WorldModel w = room();
  w.addObject(car(10.0, 5.0, 0.0));  // rear face at x = 7.85
  const auto hit = w.castRay(2.0, 5.0, 0.0, 30.0);
  EXPECT_NEAR(hit.distance, 5.85, 1e-9);
  EXPECT_EQ(hit.object_index, 0);
  EXPECT_EQ(hit.face, 1);  // back
  EXPECT_NEAR(hit.face_coordinate, 0.9, 1e-9);
  // A ray passing beside the car still reaches the wall.
  EXPECT_NEAR(w.castRay(2.0, 7.0, 0.0, 30.0).distance, 17.5, 1e-9);
}

TEST(WorldModel, BoxFacesAndCoordinates) {
  const ObjectBox box = car(0.0, 0.0, M_PI / 2);  // front faces +y
  const auto from_front = nifti_sim::intersectBox(box, 0.0, 10.0, 0.0, -1.0);
  EXPECT_EQ(from_front.face, 0);
  EXPECT_NEAR(from_front.distance, 10.0 - 2.15, 1e-9);
  const auto from_east = nifti_sim::intersectBox(box, 10.0, 1.0, -1.0, 0.0);
  EXPECT_EQ(from_east.face, 3);  // the car's right side faces -x_local... rotated to +x world
  EXPECT_NEAR(from_east.distance, 10.0 - 0.9, 1e-9);
  EXPECT_TRUE(std::isinf(nifti_sim::intersectBox(box, 10.0, 5.0, -1.0, 0.0).distance));
}

TEST(WorldModel, PanoramaShowsTheCarAheadInItsColour) {
  WorldModel w = room();
  w.addObject(car(8.0, 5.0, 0.0));
  const int width = 64, height = 32;
  std::vector<double> az(width), el(height);
  for (int c = 0; c < width; ++c) az[c] = M_PI - 2 * M_PI * (c + 0.5) / width;
  for (int r = 0; r < height; ++r) el[r] = M_PI / 4 - (M_PI / 2) * (r + 0.5) / height;
  nifti_sim::PanoramaSettings s;
  s.pixel_noise = 0.0;
  const auto img = w.renderPanorama(2.0, 5.0, 0.0, az, el, s);
  ASSERT_EQ(img.size(), static_cast<size_t>(width * height * 3));
  // Centre column looks forward at the car's rear; the row just above the horizon sees the body paint.
  const int c = width / 2, r = height / 2 - 1;  // z = 0.94 m on the rear face: paint
  const std::uint8_t* px = &img[(r * width + c) * 3];
  EXPECT_GT(px[0], px[1] + 40);
  EXPECT_GT(px[0], px[2] + 40);
  // Behind the robot (column 0) only grey concrete: no dominant red.
  const std::uint8_t* back = &img[(r * width + 0) * 3];
  EXPECT_LT(std::abs(int(back[0]) - int(back[2])), 25);
}

namespace {

// A 96 x 96 view of the car's rear 6 m ahead (about 35 deg across), no sensor noise.
std::vector<std::uint8_t> rearView(std::uint32_t seed, int* width, int* height) {
  WorldModel w = room();
  ObjectBox box = car(10.15, 5.0, 0.0);  // rear face at x = 8.0
  box.texture_seed = seed;
  w.addObject(box);
  *width = 96;
  *height = 96;
  std::vector<double> az(*width), el(*height);
  for (int c = 0; c < *width; ++c) az[c] = 0.3 - 0.6 * (c + 0.5) / *width;
  for (int r = 0; r < *height; ++r) el[r] = 0.3 - 0.6 * (r + 0.5) / *height;
  nifti_sim::PanoramaSettings s;
  s.pixel_noise = 0.0;
  return w.renderPanorama(2.0, 5.0, 0.0, az, el, s);
}

}  // namespace

TEST(WorldModel, CarLookIsFixedByItsSeedAndVariesAcrossSeeds) {
  int width, height;
  const auto a = rearView(1, &width, &height);
  EXPECT_EQ(a, rearView(1, &width, &height));  // deterministic
  // Different seeds draw different styles: many seeds give many distinct images, and the outline (which
  // pixels show the car rather than the wall behind it) differs between some of them.
  int differing = 0;
  for (std::uint32_t seed = 2; seed < 12; ++seed) {
    const auto b = rearView(seed, &width, &height);
    int changed = 0;
    for (size_t i = 0; i < a.size(); ++i) changed += std::abs(int(a[i]) - int(b[i])) > 20;
    differing += changed > 0.02 * a.size();  // the car covers about a fifth of the view
  }
  EXPECT_GE(differing, 8);
}

TEST(WorldModel, FloorIsDarkBesideACarOnly) {
  WorldModel with_car = room(), empty = room();
  with_car.addObject(car(10.0, 5.0, 0.0));  // footprint x 7.85..12.15, y 4.1..5.9
  // Rays along +x that pass the car's left side; the floor is seen 8 m ahead, at x = 10.
  const std::vector<double> az = {0.0}, el = {-std::atan(0.8 / 8.0)};
  nifti_sim::PanoramaSettings s;
  s.pixel_noise = 0.0;
  for (double gap : {0.1, 0.8}) {
    const double y = 5.9 + gap;
    const auto shaded = with_car.renderPanorama(2.0, y, 0.0, az, el, s);
    const auto plain = empty.renderPanorama(2.0, y, 0.0, az, el, s);
    if (gap < 0.3) {
      EXPECT_LT(shaded[0] + 10, plain[0]) << "gap " << gap;  // in the car's contact shadow
    } else {
      EXPECT_EQ(shaded, plain) << "gap " << gap;  // too far away to be shaded
    }
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
