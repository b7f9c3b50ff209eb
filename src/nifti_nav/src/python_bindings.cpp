// Python bindings of the grid search: nifti_nav._search.astar.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <stdexcept>
#include <tuple>
#include <vector>

#include "nifti_nav/grid_astar.h"

namespace py = pybind11;

PYBIND11_MODULE(_search, m) {
  m.doc() = "Grid search kernels of nifti_nav";
  m.def(
      "astar",
      [](const py::array_t<float, py::array::c_style>& costs, std::tuple<int, int> start,
         std::tuple<int, int> goal) -> py::object {
        if (costs.ndim() != 2) throw std::invalid_argument("costs must be a 2-D float32 array (rows, cols)");
        const nifti_nav::GridAstar search(costs.data(), static_cast<int>(costs.shape(0)),
                                          static_cast<int>(costs.shape(1)));
        std::size_t expanded = 0;
        std::vector<nifti_nav::GridCell> cells;
        {
          py::gil_scoped_release release;  // nav plans in a background thread while it drives
          cells = search.search({std::get<0>(start), std::get<1>(start)}, {std::get<0>(goal), std::get<1>(goal)},
                                &expanded);
        }
        if (cells.empty()) return py::none();
        py::list out;
        for (const auto& c : cells) out.append(py::make_tuple(c.row, c.col));
        return std::move(out);
      },
      py::arg("costs"), py::arg("start"), py::arg("goal"),
      "(row, col) cells from start to goal over a C-contiguous float32 grid of entry costs (inf = blocked: "
      "see nifti_nav/grid_astar.h), or None when the goal cannot be reached.");
}
