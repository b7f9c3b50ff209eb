// Python bindings of the simulator kernels: nifti_sim._kernels.WorldModel.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <stdexcept>
#include <string>

#include "nifti_sim/world_model.h"

namespace py = pybind11;
using nifti_sim::ObjectBox;
using nifti_sim::ObjectClass;
using nifti_sim::PanoramaSettings;
using nifti_sim::WorldModel;

namespace {

std::vector<double> toVector(const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
  if (a.ndim() != 1) throw std::invalid_argument("expected a 1-D array of angles");
  return std::vector<double>(a.data(), a.data() + a.size());
}

WorldModel makeWorld(const py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>& occupied,
                     double resolution, double origin_x, double origin_y, double origin_yaw) {
  if (occupied.ndim() != 2) throw std::invalid_argument("occupancy must be a 2-D array (rows, columns)");
  const int rows = static_cast<int>(occupied.shape(0)), cols = static_cast<int>(occupied.shape(1));
  std::vector<std::uint8_t> cells(occupied.data(), occupied.data() + occupied.size());
  return WorldModel(std::move(cells), cols, rows, resolution, origin_x, origin_y, origin_yaw);
}

}  // namespace

PYBIND11_MODULE(_kernels, m) {
  m.doc() = "Ray casting and panorama rendering kernels of the NIFTi simulator";

  py::enum_<ObjectClass>(m, "ObjectClass")
      .value("BOX", ObjectClass::kBox)
      .value("CAR", ObjectClass::kCar)
      .value("CONTAINER", ObjectClass::kContainer);

  py::class_<WorldModel>(m, "WorldModel")
      .def(py::init(&makeWorld), py::arg("occupied"), py::arg("resolution"), py::arg("origin_x"),
           py::arg("origin_y"), py::arg("origin_yaw"),
           "occupied: uint8 array, row 0 = top image row; nonzero = wall")
      .def(
          "add_object",
          [](WorldModel& w, ObjectClass cls, double x, double y, double yaw, double length, double width,
             double height, std::tuple<double, double, double> rgb, std::uint32_t seed) {
            ObjectBox box;
            box.object_class = cls;
            box.x = x;
            box.y = y;
            box.yaw = yaw;
            box.length = length;
            box.width = width;
            box.height = height;
            box.color = {static_cast<float>(std::get<0>(rgb)), static_cast<float>(std::get<1>(rgb)),
                         static_cast<float>(std::get<2>(rgb))};
            box.texture_seed = seed;
            w.addObject(box);
          },
          py::arg("object_class"), py::arg("x"), py::arg("y"), py::arg("yaw"), py::arg("length"),
          py::arg("width"), py::arg("height"), py::arg("rgb"), py::arg("texture_seed") = 0)
      .def("is_wall_at", &WorldModel::isWallAt, py::arg("x"), py::arg("y"))
      .def(
          "cast_ray",
          [](const WorldModel& w, double x, double y, double angle, double max_range) {
            const auto h = w.castRay(x, y, angle, max_range);
            return py::make_tuple(h.distance, h.object_index);
          },
          py::arg("x"), py::arg("y"), py::arg("angle"), py::arg("max_range"),
          "(distance, object index or -1 for a wall); distance inf when nothing is hit")
      .def(
          "cast_rays",
          [](const WorldModel& w, double x, double y, const py::array_t<double>& angles, double max_range) {
            std::vector<double> ranges;
            {
              const auto a = toVector(angles);
              py::gil_scoped_release release;
              ranges = w.castRays(x, y, a, max_range);
            }
            py::array_t<double> out(ranges.size());
            std::memcpy(out.mutable_data(), ranges.data(), ranges.size() * sizeof(double));
            return out;
          },
          py::arg("x"), py::arg("y"), py::arg("angles"), py::arg("max_range"))
      .def(
          "render_panorama",
          [](const WorldModel& w, double x, double y, double yaw, const py::array_t<double>& azimuths,
             const py::array_t<double>& elevations, double camera_height, double wall_height, double light_gain,
             double pixel_noise, std::uint32_t frame_seed) {
            PanoramaSettings s;
            s.camera_height = camera_height;
            s.wall_height = wall_height;
            s.light_gain = light_gain;
            s.pixel_noise = pixel_noise;
            s.frame_seed = frame_seed;
            const auto az = toVector(azimuths), el = toVector(elevations);
            std::vector<std::uint8_t> pixels;
            {
              py::gil_scoped_release release;
              pixels = w.renderPanorama(x, y, yaw, az, el, s);
            }
            py::array_t<std::uint8_t> out({static_cast<py::ssize_t>(el.size()), static_cast<py::ssize_t>(az.size()),
                                           static_cast<py::ssize_t>(3)});
            std::memcpy(out.mutable_data(), pixels.data(), pixels.size());
            return out;
          },
          py::arg("x"), py::arg("y"), py::arg("yaw"), py::arg("azimuths"), py::arg("elevations"),
          py::arg("camera_height"), py::arg("wall_height"), py::arg("light_gain") = 1.0,
          py::arg("pixel_noise") = 3.0, py::arg("frame_seed") = 0);
}
