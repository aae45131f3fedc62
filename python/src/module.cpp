// cellmatrix._core: the in-process Python API (pybind11) over the C++ library. The Python
// package (python/cellmatrix/__init__.py) wraps it: Simulation.from_file/from_dict, stepping
// with the GIL released, zero-copy read-only NumPy views of the lattice and the fields,
// cells/measures/energies as data, outputs through the output registry, checkpoints, the
// registries as data (describe) and the VTI reader (open_run).
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "cellmatrix/core/build_info.hpp"
#include "cellmatrix/core/checkpoint_archive.hpp"
#include "cellmatrix/core/error.hpp"
#include "cellmatrix/core/validate.hpp"
#include "cellmatrix/io/vti_reader.hpp"
#include "cellmatrix/morphometry/measures.hpp"
#include "cellmatrix/scenario/outputs_section.hpp"
#include "cellmatrix/scenario/scenario.hpp"
#include "cellmatrix/scenario/section_registry.hpp"
#include "cellmatrix/scenario/substrate_section.hpp"

namespace py = pybind11;
using namespace cellmatrix;  // NOLINT(google-build-using-namespace): the module binds it all

namespace {

// ---- Python values → TOML (Simulation.from_dict, add_output options).

toml::table table_of(const py::dict& dict, const std::string& path);

std::unique_ptr<toml::node> node_of(const py::handle& value, const std::string& path) {
  // bool before int (a Python bool is an int); NumPy scalars by their protocols.
  const bool numpy_bool = py::hasattr(value, "dtype") &&
                          py::str(value.attr("dtype").attr("kind")).cast<std::string>() == "b";
  if (py::isinstance<py::bool_>(value) || numpy_bool) {
    return std::make_unique<toml::value<bool>>(PyObject_IsTrue(value.ptr()) == 1);
  }
  if (PyIndex_Check(value.ptr()) != 0) {
    int overflow = 0;
    const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()));
    if (!index) throw py::error_already_set();
    const long long v = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
    if (overflow != 0) {
      throw InputError("<dict>", 0, path, "'" + path + "': the integer does not fit 64 bits");
    }
    return std::make_unique<toml::value<std::int64_t>>(static_cast<std::int64_t>(v));
  }
  if (py::isinstance<py::float_>(value) || py::hasattr(value, "__float__")) {
    return std::make_unique<toml::value<double>>(
        py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>());
  }
  if (py::isinstance<py::str>(value)) {
    return std::make_unique<toml::value<std::string>>(value.cast<std::string>());
  }
  if (py::isinstance<py::dict>(value)) {
    return std::make_unique<toml::table>(table_of(value.cast<py::dict>(), path));
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    auto array = std::make_unique<toml::array>();
    std::size_t i = 0;
    for (const py::handle item : value) {
      std::unique_ptr<toml::node> node = node_of(item, path + "." + std::to_string(i++));
      node->visit([&](auto&& n) { array->push_back(std::move(n)); });
    }
    return array;
  }
  throw InputError("<dict>", 0, path,
                   "'" + path + "': a " + std::string(py::str(value.get_type().attr("__name__"))) +
                       " is not a scenario value (bool, int, float, str, list or dict)");
}

toml::table table_of(const py::dict& dict, const std::string& path) {
  toml::table table;
  for (const auto& [key, value] : dict) {
    const std::string name = py::str(key);
    const std::string child = path.empty() ? name : path + "." + name;
    std::unique_ptr<toml::node> node = node_of(value, child);
    node->visit([&](auto&& n) { table.insert_or_assign(name, std::move(n)); });
  }
  return table;
}

std::string override_text(const py::handle& key, const py::handle& value);

std::vector<std::string> override_texts(const py::dict& overrides) {
  std::vector<std::string> texts;
  for (const auto& [key, value] : overrides) texts.push_back(override_text(key, value));
  return texts;
}

// "KEY=LITERAL" as --set takes it: the value written by the TOML formatter (strings quoted
// and escaped, floats to 17 digits so they read back bit-exactly). A dict is refused: give
// one dotted key per entry ("energy.area.lambda.cell").
std::string override_text(const py::handle& key, const py::handle& value) {
  const std::string name = py::str(key);
  if (py::isinstance<py::dict>(value)) {
    throw InputError(
        "--set", 0, name,
        "'" + name + "': give a dict as one dotted key per entry (" + name + ".ENTRY = value)");
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    for (const py::handle item : value) {
      if (py::isinstance<py::dict>(item)) {
        throw InputError("--set", 0, name,
                         "'" + name +
                             "': a list of tables cannot be an override (give one dotted "
                             "key per entry, e.g. " +
                             name + ".0.KEY)");
      }
    }
  }
  toml::table holder;
  std::unique_ptr<toml::node> node = node_of(value, name);
  node->visit([&](auto&& n) { holder.insert("v", std::move(n)); });
  std::string literal = format_toml(holder);
  literal = literal.substr(literal.find('=') + 1);
  while (!literal.empty() && (literal.back() == '\n' || literal.back() == ' ')) literal.pop_back();
  while (!literal.empty() && literal.front() == ' ') literal.erase(literal.begin());
  return name + "=" + literal;
}

// ---- The simulation object.

struct PySimulation {
  Scenario scenario;
  std::unique_ptr<Simulation> simulation;
  // While run()/step() works without the GIL, other threads must not touch the simulation;
  // its own callback (between MCS, with the GIL) may.
  bool running = false;
  bool in_callback = false;
  bool broken = false;  // a failed checkpoint load may have overwritten part of the state

  explicit PySimulation(Scenario s)
      : scenario(std::move(s)),
        simulation(std::make_unique<Simulation>(build_simulation(scenario))) {
    // A checkpoint belongs to the scenario the simulation was built from.
    simulation->set_scenario_hash(content_hash(format_toml(scenario.resolved())));
    // Python shows the state before the first MCS (e.g. a static stretch's strain field).
    simulation->prepare();
  }

  // Every method but the views calls this first.
  void check_usable() const {
    if (broken) {
      throw std::runtime_error(
          "this simulation was partly overwritten by a failed checkpoint load: build a new one");
    }
    if (running && !in_callback) {
      throw std::runtime_error("the simulation is stepping in another thread");
    }
  }
};

ScenarioOptions options_of(const py::dict& overrides, const py::object& seed,
                           const py::object& mcs) {
  ScenarioOptions options;
  options.overrides = override_texts(overrides);
  if (!seed.is_none()) options.seed = seed.cast<std::uint64_t>();
  if (!mcs.is_none()) options.mcs = mcs.cast<std::int64_t>();
  return options;
}

// A read-only NumPy view of `count` × components values of type T at `origin` with the
// lattice's row stride, kept alive by `owner`.
template <class T>
py::array view(const T* origin, int width, int height, std::ptrdiff_t stride_elements,
               std::vector<py::ssize_t> trailing_shape, const py::object& owner) {
  std::vector<py::ssize_t> shape{height, width};
  std::vector<py::ssize_t> strides{static_cast<py::ssize_t>(stride_elements * sizeof(T)),
                                   static_cast<py::ssize_t>(sizeof(T))};
  py::ssize_t element = sizeof(T);
  for (const py::ssize_t n : trailing_shape) {
    shape.push_back(n);
    element /= n;
  }
  for (std::size_t i = 2; i < shape.size(); ++i) strides.push_back(element);
  using Scalar = std::conditional_t<std::is_same_v<T, CellId>, CellId, double>;
  py::array array(py::dtype::of<Scalar>(), shape, strides, origin, owner);
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return array;
}

py::array lattice_view(const py::object& self) {
  const Lattice& lattice = self.cast<PySimulation&>().simulation->state().lattice();
  const CellId* origin = lattice.data() + lattice.index(0, 0);
  return view(origin, lattice.width(), lattice.height(), lattice.index(0, 1) - lattice.index(0, 0),
              {}, self);
}

py::array kinds_array(const PySimulation& self) {
  const CpmState& state = self.simulation->state();
  const Lattice& lattice = state.lattice();
  py::array_t<std::uint32_t> kinds({lattice.height(), lattice.width()});
  auto out = kinds.mutable_unchecked<2>();
  for (int y = 0; y < lattice.height(); ++y) {
    for (int x = 0; x < lattice.width(); ++x) out(y, x) = state.cells().kind(lattice.at(x, y));
  }
  return kinds;
}

py::array field_view(const py::object& self, const std::string& name) {
  self.cast<PySimulation&>().check_usable();  // a first read may refresh the stresses
  FieldRegistry& fields = self.cast<PySimulation&>().simulation->fields();
  if (!fields.has(name)) {
    std::vector<std::string> names;
    for (const auto& [n, f] : fields.entries()) names.push_back(n);
    std::string message = "no field '" + name + "'";
    if (auto near = closest_match(name, names)) message += " (did you mean '" + *near + "'?)";
    throw py::key_error(message);
  }
  const FieldBase& base = *fields.entries().at(name);
  auto make = [&](auto tag, std::vector<py::ssize_t> trailing) {
    using T = decltype(tag);
    const SiteField<T>& field = fields.read<T>(name);  // a reader: stresses get computed
    const LatticeGeometry& g = field.geometry();
    return view(&field.at(0, 0), g.width, g.height, g.stride(), std::move(trailing), self);
  };
  if (base.value_type() == typeid(double)) return make(double{}, {});
  if (base.value_type() == typeid(Principal)) return make(Principal{}, {4});
  if (base.value_type() == typeid(SymTensor2)) return make(SymTensor2{}, {3});
  throw py::type_error("field '" + name + "' holds values the API cannot show");
}

// The substrate's nodal displacement (m) as a read-only (ny + 1, nx + 1, 2) view; None without
// a substrate.
py::object displacement_view(const py::object& self) {
  const Substrate* substrate = self.cast<PySimulation&>().simulation->substrate();
  if (substrate == nullptr) return py::none();
  const StructuredMesh& mesh = substrate->problem().mesh;
  py::array array(
      py::dtype::of<double>(), std::vector<py::ssize_t>{mesh.ny + 1, mesh.nx + 1, 2},
      std::vector<py::ssize_t>{static_cast<py::ssize_t>(2 * (mesh.nx + 1) * sizeof(double)),
                               2 * sizeof(double), sizeof(double)},
      substrate->displacement().data(), self);
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return array;
}

py::dict cells_columns(const PySimulation& self) {
  const CellRegistry& cells = self.simulation->state().cells();
  std::vector<std::int64_t> id, area, perimeter;
  std::vector<std::string> kind;
  std::vector<double> cx, cy, length, eccentricity, orientation;
  for (CellId c = 1; c < cells.cell_count(); ++c) {
    const CellMoments& m = cells.moments(c);
    if (m.area == 0) continue;
    const CellShape s = cells.shape(c);
    id.push_back(c);
    kind.push_back(cells.kinds()[cells.kind(c)].name);
    area.push_back(m.area);
    perimeter.push_back(m.perimeter);
    cx.push_back(s.centroid_x);
    cy.push_back(s.centroid_y);
    length.push_back(s.length);
    eccentricity.push_back(s.eccentricity);
    orientation.push_back(s.orientation_deg);
  }
  py::dict out;
  out["cell"] = py::array(py::cast(id));
  out["kind"] = kind;
  out["area_px"] = py::array(py::cast(area));
  out["perimeter_px"] = py::array(py::cast(perimeter));
  out["centroid_x_px"] = py::array(py::cast(cx));
  out["centroid_y_px"] = py::array(py::cast(cy));
  out["length_px"] = py::array(py::cast(length));
  out["eccentricity"] = py::array(py::cast(eccentricity));
  out["orientation_deg"] = py::array(py::cast(orientation));
  return out;
}

double measure(PySimulation& self, const std::string& name) {
  self.check_usable();
  const morphometry::ScalarMeasure* m = morphometry::find_scalar_measure(name);
  if (m == nullptr) {
    std::vector<std::string> names;
    for (const auto& s : morphometry::scalar_measures()) names.emplace_back(s.name);
    std::string message = "unknown measure '" + name + "'";
    if (auto near = closest_match(name, names)) message += " (did you mean '" + *near + "'?)";
    throw py::key_error(message);
  }
  // The context metrics.csv uses (stretch axis, order radius, skeleton options).
  const MetricsSettings settings = metrics_settings(*self.simulation, self.scenario);
  const morphometry::MeasureContext context{self.simulation->state(), &self.simulation->fields(),
                                            settings.closing_angle_deg, settings.order_radius};
  return m->evaluate(context);
}

py::dict energy(const PySimulation& self) {
  py::dict out;
  const Hamiltonian& h = self.simulation->hamiltonian();
  double total = 0.0;
  for (const auto& term : h.terms()) {
    const double e = term->total_energy(self.simulation->state());
    out[py::str(std::string(term->name()))] = e;
    total += e;
  }
  out["total"] = total;
  return out;
}

// Runs `n` MCS without the GIL through Simulation::run (a whole run: observers fire at its last
// MCS, as `cellmatrix run`'s do) or Simulation::advance (step(): triggers only). `callback` is
// called with the GIL every `every` MCS; Ctrl-C is honoured between MCS.
void run(PySimulation& self, std::int64_t n, std::int64_t every, const py::object& callback,
         bool whole_run) {
  self.check_usable();
  if (n < 0) throw py::value_error("mcs must be >= 0");
  if (every < 0) throw py::value_error("every must be >= 0");
  const bool calls = !callback.is_none() && every > 0;
  const std::int64_t start = self.simulation->mcs();
  const auto on_step = [&](std::int64_t done) {
    const bool call = calls && (done - start) % every == 0;
    if (!call && (done - start) % 16 != 0) return;
    py::gil_scoped_acquire held;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!call) return;
    self.in_callback = true;
    try {
      callback();
    } catch (...) {
      self.in_callback = false;
      throw;
    }
    self.in_callback = false;
  };
  const bool was_running = self.running;  // a step() from inside a callback
  self.running = true;
  try {
    py::gil_scoped_release released;
    if (whole_run) {
      self.simulation->run(n, on_step);
    } else {
      self.simulation->advance(n, on_step);
    }
  } catch (...) {
    self.running = was_running;
    throw;
  }
  self.running = was_running;
}

// A parameter changed between MCS (the steppable pattern of CompuCell3D): the scenario with
// the new value is validated as a whole (errors as from a file, at "<set>"), then applied to
// the running simulation where that is meaningful. Energy terms and biases are rebuilt from
// their tables (they are pure functions of them); the temperature goes to the CPM sweep; a
// stretch becomes the substrate's new boundary load (solved at once when no traction re-solves
// it every MCS). Anything else would need another simulation and is refused.
void set_parameter(PySimulation& self, const std::string& key, const py::object& value) {
  self.check_usable();
  toml::table root = self.scenario.resolved();
  apply_override(root, parse_override(override_text(py::str(key), value)));
  Scenario next = load_scenario_table(std::move(root), "<set>", self.scenario.directory);
  Simulation& sim = *self.simulation;
  // energy.NAME.KEY...: KEY is the term's own key.
  std::vector<std::string> parts;
  for (std::size_t at = 0; at <= key.size();) {
    const std::size_t dot = std::min(key.find('.', at), key.size());
    parts.push_back(key.substr(at, dot - at));
    at = dot + 1;
  }
  const std::string term_key = parts.size() > 2 ? parts[2] : "";
  if (parts.front() == "energy" && !term_key.empty() && term_key != "type" &&
      term_key != "neighbourhood" && term_key != "order" && term_key != "radius") {
    // Every part is built before any is replaced: a term that refuses its new values (an
    // unknown kind, a missing field) leaves the Hamiltonian as it was.
    std::vector<HamiltonianParts> rebuilt =
        energy_parts(next, {sim.state().lattice(), sim.state().cells(), sim.fields()});
    Hamiltonian& hamiltonian = sim.hamiltonian();
    hamiltonian.clear_terms_and_biases();
    for (HamiltonianParts& part : rebuilt) hamiltonian.add(std::move(part));
  } else if (key == "cpm.temperature") {
    sim.cpm_sweep()->set_temperature(next.cpm().real("temperature"));
  } else if ((key == "substrate.stretch_stress" || key == "substrate.stretch_angle_deg") &&
             next.substrate() != nullptr && next.substrate()->text("boundary") == "stretch") {
    if (stretch_protocol(*next.substrate()).time_dependent() ||
        sim.substrate()->viscoelasticity() != nullptr) {
      // The stretch phase owns a cyclic protocol and would overwrite the new load next MCS; a
      // substrate with memory would take an extra time step from the solve below.
      throw InputError("<set>", 0, key,
                       "'" + key +
                           "' cannot change during a cyclic stretch or on a "
                           "viscoelastic substrate: build a new Simulation");
    }
    Substrate& substrate = *sim.substrate();
    std::vector<double> load = boundary_load_from(*next.substrate(), substrate.problem().mesh);
    std::vector<double> previous = substrate.boundary_load();
    substrate.set_boundary_load(std::move(load));
    if (next.traction() == nullptr) {
      try {
        substrate.solve();
        substrate.update_fields();
      } catch (...) {
        substrate.set_boundary_load(std::move(previous));  // the load as it was
        throw;
      }
    }
  } else {
    throw InputError("<set>", 0, key,
                     "'" + key +
                         "' cannot change during a run (energy.NAME keys other than type and "
                         "the neighbourhood, cpm.temperature and a stretch's stretch_stress or "
                         "stretch_angle_deg can): build a new Simulation");
  }
  self.scenario = std::move(next);
}

py::list describe() {
  py::list sections;
  for (const SectionEntry& section : section_registry()) {
    for (const ObjectSpec* spec : section.specs()) {
      py::list params;
      for (const ParamSpec& p : spec->params) {
        py::dict param;
        param["key"] = p.key;
        param["type"] = param_type_name(p.type);
        param["unit"] = p.unit;
        param["min"] = p.min ? py::cast(*p.min) : py::none();
        param["max"] = p.max ? py::cast(*p.max) : py::none();
        param["default"] = p.default_toml.empty() ? py::none() : py::cast(p.default_toml);
        param["doc"] = p.doc;
        param["choices"] = p.choices;
        params.append(param);
      }
      py::dict entry;
      entry["section"] = section.name;
      entry["type"] = section.typing == SectionTyping::kUntyped ? py::none() : py::cast(spec->type);
      entry["doc"] = spec->doc;
      entry["params"] = params;
      sections.append(entry);
    }
  }
  return sections;
}

py::dict read_vti_arrays(const std::string& path) {
  const VtiImage image = read_vti(path);
  py::dict out;
  for (const VtiArray& a : image.arrays) {
    // Point data (the substrate's nodal displacement) is one larger along both axes.
    const int nodal = a.point_data ? 1 : 0;
    std::vector<py::ssize_t> shape{image.height + nodal, image.width + nodal};
    if (a.components > 1) shape.push_back(a.components);
    std::visit(
        [&](const auto& values) {
          using T = typename std::decay_t<decltype(values)>::value_type;
          py::array_t<T> array(shape);
          std::copy(values.begin(), values.end(), array.mutable_data());
          out[py::str(a.name)] = array;
        },
        a.values);
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "cellmatrix's C++ core (use the cellmatrix package)";
  m.attr("__version__") = CELLMATRIX_VERSION;
  m.attr("git_hash") = CELLMATRIX_GIT_HASH;
  static py::exception<InputError> scenario_error(m, "ScenarioError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      const py::object type = py::reinterpret_borrow<py::object>(scenario_error.ptr());
      py::object error = type(e.located_message());
      error.attr("file") = e.file();
      error.attr("line") = e.line();
      error.attr("key") = e.key();
      error.attr("message") = std::string(e.what());
      PyErr_SetObject(scenario_error.ptr(), error.ptr());
    }
  });

  py::class_<PySimulation>(m, "Simulation")
      .def_static(
          "from_file",
          [](const std::string& path, const py::dict& overrides, const py::object& seed,
             const py::object& mcs) {
            return std::make_unique<PySimulation>(
                load_scenario(path, options_of(overrides, seed, mcs)));
          },
          py::arg("path"), py::arg("overrides") = py::dict(), py::arg("seed") = py::none(),
          py::arg("mcs") = py::none())
      .def_static(
          "from_dict",
          [](const py::dict& scenario, const py::dict& overrides, const py::object& seed,
             const py::object& mcs, const std::string& directory) {
            return std::make_unique<PySimulation>(load_scenario_table(
                table_of(scenario, ""), "<dict>", directory, options_of(overrides, seed, mcs)));
          },
          py::arg("scenario"), py::arg("overrides") = py::dict(), py::arg("seed") = py::none(),
          py::arg("mcs") = py::none(), py::arg("directory") = ".")
      .def_static("default_scenario_text", [] { return default_scenario_text(); })
      .def(
          "step", [](PySimulation& self, std::int64_t n) { run(self, n, 0, py::none(), false); },
          py::arg("n") = 1)
      .def(
          "run",
          [](PySimulation& self, std::int64_t n, std::int64_t every, const py::object& callback) {
            run(self, n, every, callback, true);
          },
          py::arg("mcs"), py::arg("every") = 0, py::arg("callback") = py::none())
      .def_property_readonly("mcs", [](const PySimulation& s) { return s.simulation->mcs(); })
      .def_property_readonly("seed", [](const PySimulation& s) { return s.simulation->seed(); })
      .def_property_readonly("scenario_mcs", [](const PySimulation& s) { return s.scenario.mcs(); })
      .def_property_readonly("lattice", &lattice_view)
      .def_property_readonly("kinds", &kinds_array)
      .def_property_readonly("kind_names",
                             [](const PySimulation& s) {
                               std::vector<std::string> names;
                               for (const CellKind& k : s.simulation->state().cells().kinds()) {
                                 names.push_back(k.name);
                               }
                               return names;
                             })
      .def_property_readonly(
          "spacing_um",
          [](const PySimulation& s) { return s.simulation->state().lattice().spacing_um(); })
      .def("field", &field_view, py::arg("name"))
      .def_property_readonly("displacement", &displacement_view)
      .def("field_names",
           [](const PySimulation& s) {
             std::vector<std::string> names;
             for (const auto& [n, f] : s.simulation->fields().entries()) names.push_back(n);
             return names;
           })
      .def("cell_columns", &cells_columns)
      .def("measure", &measure, py::arg("name"))
      .def("energy", &energy)
      .def("phases", [](const PySimulation& s) { return s.simulation->phase_names(); })
      .def("resolved_scenario",
           [](const PySimulation& s) { return format_toml(s.scenario.resolved()); })
      .def(
          "add_output",
          [](PySimulation& self, const std::string& type, const std::string& out,
             const py::dict& options) {
            self.check_usable();
            add_output(*self.simulation, self.scenario, type, table_of(options, ""), out,
                       "<add_output>");
          },
          py::arg("type"), py::arg("out"), py::arg("options") = py::dict())
      .def("set", &set_parameter, py::arg("key"), py::arg("value"))
      .def("finish",
           [](PySimulation& s) {
             s.check_usable();
             s.simulation->finish();
           })
      .def(
          "save_checkpoint",
          [](const PySimulation& s, const std::string& path) {
            s.check_usable();
            s.simulation->write_checkpoint(path);
          },
          py::arg("path"))
      .def(
          "load_checkpoint",
          [](PySimulation& s, const std::string& path, bool other_scenario) {
            s.check_usable();
            const std::string own = s.simulation->scenario_hash();
            // Opt-in: a state saved from other parameters (comparisons from one state).
            if (other_scenario) {
              s.simulation->set_scenario_hash(read_checkpoint_file(path).header.scenario_hash);
            }
            try {
              s.simulation->read_checkpoint(path);
            } catch (...) {
              s.simulation->set_scenario_hash(own);
              s.broken = true;
              throw;
            }
            s.simulation->set_scenario_hash(own);
          },
          py::arg("path"), py::arg("other_scenario") = false);

  m.def("describe", &describe);
  m.def("measure_names", [] {
    std::vector<std::string> names;
    for (const auto& s : morphometry::scalar_measures()) names.emplace_back(s.name);
    return names;
  });
  m.def("read_vti", &read_vti_arrays, py::arg("path"));
}
