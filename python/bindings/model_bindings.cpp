// The ego-motion model: trained from recordings as `imd train` trains it, loaded and saved as
// its folder, and its prediction of the flow's mean and covariance for robot velocities.

#include <pybind11/stl.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "conversions.hpp"
#include "errors.hpp"
#include "keywords.hpp"
#include "model.hpp"

namespace imd::python {

void bind_model(py::module_& m) {
  py::class_<Model, std::shared_ptr<Model>>(m, "_Model")
      .def_static("train", [](const std::vector<std::string>& recordings, const std::string& kind, const std::string& preset,
                              const py::kwargs& kwargs) {
                    Keywords k(kwargs);
                    const ModelTrainingOptions options = training_from(k, is_paper_preset(preset), kind);
                    k.finish("Model.train");
                    TrainedModel trained = with_files([&] {
                      py::gil_scoped_release release;
                      return train_model(recordings, options);
                    });
                    return std::make_shared<Model>(std::move(trained.model), std::move(trained.report));
                  }, py::arg("recordings"), py::arg("kind") = "", py::arg("preset") = "imd")
      .def_static("load", [](const std::string& folder) {
                    auto predictor = with_files([&] { return load_flow_predictor(folder); });
                    nlohmann::json report = predictor->report();
                    return std::make_shared<Model>(std::move(predictor), std::move(report));
                  }, py::arg("folder"))
      .def("save", [](const Model& model, const std::string& folder) { with_files([&] { model.predictor().save(folder); }); },
           py::arg("folder"))
      .def_property_readonly("kind", [](const Model& model) { return model.predictor().kind(); })
      .def_property_readonly("input_dimensions", [](const Model& model) { return model.predictor().input_dimensions(); })
      .def_property_readonly("report", [](const Model& model) { return json_to_python(model.report()); })
      .def("predict", [](const Model& model, const py::array_t<double, py::array::c_style | py::array::forcecast>& velocities,
                         const std::optional<py::array_t<double, py::array::c_style | py::array::forcecast>>& x,
                         const std::optional<py::array_t<double, py::array::c_style | py::array::forcecast>>& y) {
             const int dims = model.predictor().input_dimensions();
             if (velocities.ndim() != 2 || velocities.shape(1) != dims)
               throw std::invalid_argument("velocities: shape (N, " + std::to_string(dims) + ") expected (the model takes " +
                                           std::to_string(dims) + " values per sample)");
             const auto n = velocities.shape(0);
             if (x.has_value() != y.has_value()) throw std::invalid_argument("x and y: give both or neither");
             if (x && (x->ndim() != 1 || x->shape(0) != n || y->ndim() != 1 || y->shape(0) != n))
               throw std::invalid_argument("x, y: one position per velocity (" + std::to_string(n) + ") expected");
             py::array_t<double> means({n, py::ssize_t{2}});
             py::array_t<double> covariances({n, py::ssize_t{2}, py::ssize_t{2}});
             auto mv = means.mutable_unchecked<2>();
             auto cv = covariances.mutable_unchecked<3>();
             auto vv = velocities.unchecked<2>();
             const double* xs = x ? x->data() : nullptr;
             const double* ys = y ? y->data() : nullptr;
             {
               py::gil_scoped_release release;
               std::vector<double> v(static_cast<std::size_t>(dims));
               for (py::ssize_t i = 0; i < n; ++i) {
                 for (int j = 0; j < dims; ++j) v[static_cast<std::size_t>(j)] = vv(i, j);
                 const FlowField field = model.predictor().field(v);
                 const FlowPrediction p = xs ? field.at(xs[i], ys[i]) : field.at(field.cx, field.cy);
                 mv(i, 0) = p.mu_vx;
                 mv(i, 1) = p.mu_vy;
                 cv(i, 0, 0) = p.s_vx;
                 cv(i, 0, 1) = cv(i, 1, 0) = p.s_vxvy;
                 cv(i, 1, 1) = p.s_vy;
               }
             }
             return py::make_tuple(means, covariances);
           }, py::arg("velocities"), py::arg("x") = py::none(), py::arg("y") = py::none());
}

}  // namespace imd::python
