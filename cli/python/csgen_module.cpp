// The Python module `csgen` (pybind11) over the facade <csgen/csgen.h>.
//
// Exact input: every coordinate may be a str (exact decimal or "p/q"), an
// int, a fractions.Fraction (any numbers.Rational) or a float (taken as the
// exact binary number it is). Results are the dicts the command line prints
// with --json (classify, certify, transition), the graph file as a dict
// (generate), the checker's report (verify) and the validation report
// (validate). Bad input raises ValueError with the command line's one-line
// message. Long calls release the GIL.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include <sstream>

#include "csgen/csgen.h"
#include "csgen/kernel/scene_io.h"

namespace py = pybind11;

namespace {

using csgen::Rational;

// nlohmann JSON into Python objects (through the json module: the dicts
// are plain Python data, equal to what the command line prints).
py::object to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }
py::object to_python_text(const std::string& json_text) { return py::module_::import("json").attr("loads")(json_text); }

Rational exact(const py::handle& v, const std::string& place) {
  if (py::isinstance<py::bool_>(v)) throw csgen::InputError("", place, "expected a number, got a bool");
  if (py::isinstance<py::str>(v)) {
    const std::string text = v.cast<std::string>();
    csgen::ParsedNumber p = csgen::parse_exact_number(text);
    if (!p.value) throw csgen::InputError("", place, p.error + ": \"" + text.substr(0, 40) + "\"");
    return *p.value;
  }
  if (py::isinstance<py::int_>(v)) {
    csgen::ParsedNumber p = csgen::parse_exact_number(py::str(v).cast<std::string>(), {100000, 1000});
    if (!p.value) throw csgen::InputError("", place, "integer too large");
    return *p.value;
  }
  if (py::isinstance<py::float_>(v)) {
    const double d = v.cast<double>();
    if (!std::isfinite(d)) throw csgen::InputError("", place, "not a finite number");
    return csgen::rational_from_double(d);
  }
  if (py::hasattr(v, "numerator") && py::hasattr(v, "denominator")) {  // fractions.Fraction, numbers.Rational
    return exact(v.attr("numerator"), place) / exact(v.attr("denominator"), place);
  }
  throw csgen::InputError("", place, "expected a str, int, Fraction or float, got " + py::str(py::type::of(v).attr("__name__")).cast<std::string>());
}

std::vector<csgen::ExactPoint> exact_vertices(const py::handle& vertices, const std::string& place) {
  if (py::isinstance<py::str>(vertices)) return csgen::parse_vertices(vertices.cast<std::string>());
  std::vector<csgen::ExactPoint> out;
  std::size_t k = 0;
  for (const py::handle& p : py::iter(vertices)) {
    const std::string pp = place + "[" + std::to_string(k++) + "]";
    const py::sequence xy = py::reinterpret_borrow<py::sequence>(p);
    if (!py::isinstance<py::sequence>(p) || py::len(xy) != 2) throw csgen::InputError("", pp, "expected (x, y)");
    out.push_back({exact(xy[0], pp + "[0]"), exact(xy[1], pp + "[1]")});
  }
  return out;
}

std::optional<csgen::FloatGuess> float_guess(const py::object& guess) {
  if (guess.is_none()) return std::nullopt;
  csgen::FloatGuess g;
  for (const auto& p : exact_vertices(guess, "guess")) g.push_back({csgen::to_double(p.x), csgen::to_double(p.y)});
  return g;
}

csgen::ContactFormation cf_of(const csgen::Scene& scene, const py::handle& cf, const std::string& place) {
  if (py::isinstance<py::str>(cf)) return csgen::parse_contact_formation(cf.cast<std::string>(), scene, "", place);
  return csgen::parse_contact_formation(cf.cast<std::vector<std::string>>(), scene, "", place);
}

// The one-line message of an InputError, as ValueError.
template <class F>
auto guarded(F&& f) {
  try {
    return f();
  } catch (const csgen::InputError& e) {
    throw py::value_error(e.what());
  }
}

}  // namespace

PYBIND11_MODULE(csgen, m) {
  m.doc() = "Certified contact state graphs between a polygon and a planar kinematic chain (exact; every answer proven).";
  m.attr("__version__") = csgen::kVersion;

  py::class_<csgen::Scene>(m, "Scene", "An immutable scene: polygon A, chain B, seeds (exact).")
      .def_property_readonly("name", [](const csgen::Scene& s) { return s.name; })
      .def_property_readonly("links", [](const csgen::Scene& s) { return s.chain.links(); }, "number of links")
      .def_property_readonly("polygon_size", [](const csgen::Scene& s) { return s.polygon.size(); })
      .def("to_dict", [](const csgen::Scene& s) { return to_python(csgen::scene_to_json(s)); },
           "the scene in scene-file form (exact numbers as strings)")
      .def("__repr__", [](const csgen::Scene& s) {
        return "<csgen.Scene '" + s.name + "': A with " + std::to_string(s.polygon.size()) + " vertices, " +
               std::to_string(s.chain.links()) + " link(s)>";
      });

  m.def("load_scene", [](const std::string& path) { return guarded([&] { return csgen::load_scene(path); }); },
        py::arg("path_or_paper"), "A scene file (JSON), or 'paper' for the built-in example of Tang & Xiao 2007.");
  m.def("scene_from_json", [](const std::string& text) { return guarded([&] { return csgen::scene_from_text(text); }); },
        py::arg("text"), "A scene from its JSON text (the scene-file form).");
  m.def("make_scene",
        [](const py::object& polygon, const py::object& links, const py::object& joint_limits_deg, const std::string& name) {
          return guarded([&] {
            std::vector<Rational> lengths;
            std::size_t k = 0;
            for (const py::handle& l : py::iter(links)) lengths.push_back(exact(l, "links[" + std::to_string(k++) + "]"));
            std::vector<csgen::JointLimit> limits;
            if (!joint_limits_deg.is_none()) {
              for (const auto& p : exact_vertices(joint_limits_deg, "joint_limits_deg")) limits.push_back({p.x, p.y});
            }
            return csgen::make_scene(exact_vertices(polygon, "polygon"), lengths, limits, name);
          });
        },
        py::arg("polygon"), py::arg("links"), py::arg("joint_limits_deg") = py::none(), py::arg("name") = "",
        "A scene built in code: A's vertices [(x, y), ...], the link lengths, optional joint limits [(lo, hi), ...] in degrees.");

  m.def("classify",
        [](const csgen::Scene& scene, const py::object& vertices, bool check_lengths) {
          return guarded([&] {
            const auto v = exact_vertices(vertices, "vertices");
            return to_python(csgen::classify_json(scene, v, csgen::classify_configuration(scene, v, check_lengths)));
          });
        },
        py::arg("scene"), py::arg("vertices"), py::arg("check_lengths") = true,
        "The exact CF, joint states and labels of one configuration: the dict `csgen classify --json` prints. "
        "With check_lengths=False the points are classified as given (another tool's float configuration).");

  m.def("certify",
        [](const csgen::Scene& scene, const py::object& cf, const py::object& guess) {
          return guarded([&] {
            const csgen::ContactFormation f = cf_of(scene, cf, "cf");
            const auto g = float_guess(guess);
            csgen::CertifyResult r;
            {
              py::gil_scoped_release release;
              r = csgen::certify(scene, f, g);
            }
            return to_python(csgen::certify_json(scene, f, r));
          });
        },
        py::arg("scene"), py::arg("cf"), py::arg("guess") = py::none(),
        "Certify a contact state (the dict of `csgen certify --json`): from the guess, else by search.");

  m.def("transition",
        [](const csgen::Scene& scene, const py::object& from_cf, const py::object& to_cf, const py::object& guess) {
          return guarded([&] {
            const csgen::ContactFormation from = cf_of(scene, from_cf, "from_cf"), to = cf_of(scene, to_cf, "to_cf");
            const auto g = float_guess(guess);
            std::optional<csgen::TransitionReport> r;
            {
              py::gil_scoped_release release;
              r = csgen::find_certified_transition(scene, from, to, g);
            }
            return to_python(csgen::transition_json(from, to, *r));
          });
        },
        py::arg("scene"), py::arg("from_cf"), py::arg("to_cf"), py::arg("guess") = py::none(),
        "A certified neighbouring transition (the dict of `csgen transition --json`).");

  m.def("generate",
        [](const csgen::Scene& scene, int threads, bool float_only) {
          return guarded([&] {
            if (threads < 1 || threads > 256) throw csgen::InputError("", "threads", "must be between 1 and 256");
            std::string text;
            {
              py::gil_scoped_release release;
              csgen::GenerateOptions o;
              o.threads = threads;
              o.certify = !float_only;
              text = csgen::graph_text(csgen::generate(scene, o), threads);
            }
            return to_python_text(text);
          });
        },
        py::arg("scene"), py::arg("threads") = 1, py::arg("float_only") = false,
        "The LN contact state graph, as the dict of its csgen-graph/1 file.");

  m.def("verify",
        [](const std::string& path, int threads) {
          return guarded([&] {
            csgen::proofs::VerifyReport r;
            {
              py::gil_scoped_release release;
              r = csgen::verify_file(path, threads, true);
            }
            nlohmann::json j = {{"ok", r.ok},         {"format", r.format},       {"states", r.states},
                                {"transitions", r.transitions}, {"pieces", r.pieces}, {"seconds", r.seconds},
                                {"failures", nlohmann::json::array()}};
            for (const auto& f : r.failures) j["failures"].push_back({{"item", f.item}, {"reason", f.reason}});
            return to_python(j);
          });
        },
        py::arg("path"), py::arg("threads") = 1,
        "The independent checker on a graph file or a validation report: ok, counts, every failure.");

  m.def("validate",
        [](const csgen::Scene& scene, const std::string& foreign_path, double tol, int threads, bool complete) {
          return guarded([&] {
            if (!(tol > 0) || tol >= 1) throw csgen::InputError("", "tol", "must be a positive fraction of the scene's size below 1");
            std::string text;
            {
              py::gil_scoped_release release;
              csgen::ValidateOptions o;
              o.tolerance = tol;
              o.threads = threads;
              o.complete = complete;
              std::ostringstream out;
              csgen::write_validation(out, csgen::validate(scene, foreign_path, o));
              text = out.str();
            }
            return to_python_text(text);
          });
        },
        py::arg("scene"), py::arg("foreign_path"), py::arg("tol") = 1e-6, py::arg("threads") = 1, py::arg("complete") = false,
        "Cross-check another tool's float graph: the csgen-validation/1 report as a dict.");
}
