// Python bindings of the bearing localizer: nifti_vision._localizer (Options, localize, ObjectMap).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "nifti_vision/bearing_localizer.h"

namespace py = pybind11;
using nifti_vision::BearingLocalizer;
using nifti_vision::Detection;
using nifti_vision::LocalizedObject;
using nifti_vision::LocalizeResult;
using nifti_vision::LocalizerOptions;
using nifti_vision::MapObject;
using nifti_vision::ObjectMap;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::vector<Detection> toDetections(const Array& origins, const Array& directions,
                                    const std::vector<std::string>& labels, const py::object& sides,
                                    const py::object& confidences) {
  if (origins.ndim() != 2 || origins.shape(1) != 3) throw std::invalid_argument("origins must be an N x 3 array");
  if (directions.ndim() != 2 || directions.shape(1) != 3)
    throw std::invalid_argument("directions must be an N x 3 array");
  const std::size_t n = static_cast<std::size_t>(origins.shape(0));
  if (static_cast<std::size_t>(directions.shape(0)) != n || labels.size() != n)
    throw std::invalid_argument("origins, directions and labels must have the same length");
  std::vector<std::string> side_names;
  if (!sides.is_none()) {
    side_names = sides.cast<std::vector<std::string>>();
    if (side_names.size() != n) throw std::invalid_argument("sides must have one entry per detection");
  }
  std::vector<double> conf;
  if (!confidences.is_none()) {
    const Array c = confidences.cast<Array>();
    if (c.ndim() != 1 || static_cast<std::size_t>(c.shape(0)) != n)
      throw std::invalid_argument("confidences must be a 1-D array with one entry per detection");
    conf.assign(c.data(), c.data() + n);
  }
  const auto o = origins.unchecked<2>();
  const auto d = directions.unchecked<2>();
  std::vector<Detection> dets(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto i = static_cast<py::ssize_t>(k);
    dets[k].origin = Eigen::Vector3d(o(i, 0), o(i, 1), o(i, 2));
    dets[k].direction = Eigen::Vector3d(d(i, 0), d(i, 1), d(i, 2));
    dets[k].label = labels[k];
    if (!side_names.empty()) dets[k].side = nifti_vision::parseSide(side_names[k]);
    if (!conf.empty()) dets[k].confidence = conf[k];
  }
  return dets;
}

}  // namespace

PYBIND11_MODULE(_localizer, m) {
  m.doc() = "Greedy RANSAC localization of objects from bearing rays (C++ core of nifti_vision)";

  py::class_<LocalizerOptions>(m, "Options")
      .def(py::init<>())
      .def_readwrite("min_detections", &LocalizerOptions::min_detections)
      .def_readwrite("max_iterations", &LocalizerOptions::max_iterations)
      .def_readwrite("angle_threshold", &LocalizerOptions::angle_threshold)
      .def_readwrite("distance_threshold", &LocalizerOptions::distance_threshold)
      .def_readwrite("min_range", &LocalizerOptions::min_range)
      .def_readwrite("max_range", &LocalizerOptions::max_range)
      .def_readwrite("min_pair_angle", &LocalizerOptions::min_pair_angle)
      .def_readwrite("min_baseline", &LocalizerOptions::min_baseline)
      .def_readwrite("min_condition", &LocalizerOptions::min_condition)
      .def_readwrite("max_refinements", &LocalizerOptions::max_refinements)
      .def_readwrite("sample_size", &LocalizerOptions::sample_size)
      .def_readwrite("weight_by_range", &LocalizerOptions::weight_by_range)
      .def_readwrite("ground_plane", &LocalizerOptions::ground_plane)
      .def_readwrite("min_yaw_agreement", &LocalizerOptions::min_yaw_agreement)
      .def_readwrite("seed", &LocalizerOptions::seed)
      .def("validate", &LocalizerOptions::validate, "empty string when valid, else what is wrong");

  py::class_<LocalizedObject>(m, "LocalizedObject")
      .def(py::init<>())
      .def_readwrite("label", &LocalizedObject::label)
      .def_readwrite("position", &LocalizedObject::position)
      .def_readwrite("covariance", &LocalizedObject::covariance)
      .def_readwrite("support", &LocalizedObject::support)
      .def_readwrite("confidence", &LocalizedObject::confidence)
      .def_readwrite("yaw_known", &LocalizedObject::yaw_known)
      .def_readwrite("yaw", &LocalizedObject::yaw)
      .def_readwrite("rms_angle", &LocalizedObject::rms_angle)
      .def("__repr__", [](const LocalizedObject& o) {
        std::ostringstream s;
        s << "LocalizedObject(" << o.label << " at " << o.position.transpose() << ", support "
          << o.support.size() << ")";
        return s.str();
      });

  py::class_<LocalizeResult>(m, "LocalizeResult")
      .def_readonly("objects", &LocalizeResult::objects)
      .def_readonly("unused", &LocalizeResult::unused)
      .def_readonly("dropped", &LocalizeResult::dropped);

  m.def(
      "localize",
      [](const Array& origins, const Array& directions, const std::vector<std::string>& labels,
         const py::object& sides, const py::object& confidences, const LocalizerOptions& options) {
        const BearingLocalizer localizer(options);
        std::vector<Detection> dets = toDetections(origins, directions, labels, sides, confidences);
        py::gil_scoped_release release;
        return localizer.localize(dets);
      },
      py::arg("origins"), py::arg("directions"), py::arg("labels"), py::arg("sides") = py::none(),
      py::arg("confidences") = py::none(), py::arg("options") = LocalizerOptions(),
      "origins, directions: N x 3 (map frame); labels: N strings; sides: N of back/front/left/right/'' or "
      "None; confidences: N or None (1). Returns LocalizeResult; raises ValueError on bad shapes/options.");

  py::class_<MapObject>(m, "MapObject")
      .def_readonly("id", &MapObject::id)
      .def_readonly("label", &MapObject::label)
      .def_readonly("position", &MapObject::position)
      .def_readonly("covariance", &MapObject::covariance)
      .def_readonly("support", &MapObject::support)
      .def_readonly("confidence", &MapObject::confidence)
      .def_readonly("yaw_known", &MapObject::yaw_known)
      .def_readonly("yaw", &MapObject::yaw)
      .def_readonly("updates", &MapObject::updates);

  py::class_<ObjectMap>(m, "ObjectMap")
      .def(py::init<double>(), py::arg("association_distance") = 2.0)
      .def("update", &ObjectMap::update, py::arg("estimates"), "merges estimates; returns the id of each")
      .def_property_readonly("objects", &ObjectMap::objects)
      .def_property_readonly("association_distance", &ObjectMap::associationDistance)
      .def("clear", &ObjectMap::clear);
}
