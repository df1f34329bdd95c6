// exoleg._core: the leg as a robot description (export/robot_description.hpp): URDF or MJCF text.
#include <nanobind/stl/string.h>

#include <string>

#include "binding.hpp"
#include "exoleg/export/robot_description.hpp"

namespace exoleg::python {
namespace {

/// The text of `exoleg export --format FORMAT` for the model: the options of
/// robot_description_options(anthropometry) and the provenance comment.
std::string export_text(const Model& m, const std::string& format) {
  RobotDescriptionOptions o = robot_description_options(m.anthropometry);
  o.comment = provenance_comment(m.anthropometry, m.leg);
  const Result<std::string> text =
      format == "mjcf" ? try_export_mjcf(m.leg, o) : try_export_urdf(m.leg, o);
  if (!text.ok()) raise_value_error(text.error());
  return text.value();
}

/// The text of `exoleg export --links 3 --format FORMAT` for the 3-link model.
std::string export_text3(const Model3& m, const std::string& format) {
  RobotDescriptionOptions o = robot_description_options(m.anthropometry, m.leg);
  o.comment = provenance_comment(m.anthropometry, m.leg, m.options.exo_mass_thigh);
  const Result<std::string> text =
      format == "mjcf" ? try_export_mjcf(m.leg, o) : try_export_urdf(m.leg, o);
  if (!text.ok()) raise_value_error(text.error());
  return text.value();
}

}  // namespace

void bind_export(nb::module_& mod) {
  mod.def("export_text", &export_text, nb::arg("model"), nb::arg("format"),
          "The URDF (format 'urdf') or MJCF ('mjcf') of the model (docs/export.md)");
  mod.def("export_text", &export_text3, nb::arg("model"), nb::arg("format"),
          "The URDF or MJCF of the 3-link model (joints hip, knee, ankle)");
}

}  // namespace exoleg::python
