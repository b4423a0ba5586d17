#include "vbi/simulation/vehicle_input.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "vbi/core/data_paths.h"
#include "vbi/core/error.h"
#include "vbi/core/output_paths.h"

namespace vbi::simulation {

namespace {

using scene::Range;
using scene::Table;
using vehicle::BodyDof;

const std::vector<std::string> kDofNames{"lateral", "vertical", "roll", "pitch", "yaw"};

Eigen::Vector3d read_point(const Table& t, std::string_view key, std::size_t min_size) {
  const auto v = t.numbers(key, Range{-1e4, 1e4, false, false, "m"}, min_size, 3);
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < v.size(); ++i) p(static_cast<Eigen::Index>(i)) = v[i];
  return p;
}

double stiffness(const Table& t, std::string_view key) {
  return t.number(key, Range::closed(0.0, 1e12, "N/m"), 0.0);
}
double damping(const Table& t, std::string_view key) {
  return t.number(key, Range::closed(0.0, 1e10, "N s/m"), 0.0);
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

int body_index(const Table& t, std::string_view key, const std::map<std::string, int>& bodies,
               const std::vector<std::string>& order) {
  const std::string name = t.string(key);
  auto it = bodies.find(name);
  if (it == bodies.end())
    t.fail(key, fmt::format("no body named '{}'; the bodies are: {}", name, joined(order)));
  return it->second;
}

std::vector<std::string> available_presets() {
  std::vector<std::string> names;
  try {
    const auto dir = data_root() / "scenes" / "vehicles";
    if (std::filesystem::is_directory(dir))
      for (const auto& e : std::filesystem::directory_iterator(dir))
        if (e.path().extension() == ".toml") names.push_back(e.path().stem().string());
  } catch (const Error&) {
  }
  std::sort(names.begin(), names.end());
  return names;
}

bool valid_preset_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
  });
}

std::filesystem::path preset_path(const std::string& name) {
  return data_root() / "scenes" / "vehicles" / (name + ".toml");
}

vehicle::VehicleModel read_model(const Table& table) {
  vehicle::VehicleModel vm;
  vm.name = table.string("name", "vehicle");
  // Provenance, for people: read so that finish() accepts them.
  (void)table.string("description", "");
  if (table.has("sources")) (void)table.strings("sources");
  const std::string type = table.choice("type", {"multibody", "moving_force"}, "multibody");
  vm.moving_force = type == "moving_force";

  std::map<std::string, int> by_name;
  std::vector<std::string> order;
  const auto body_tables = table.tables("bodies");
  for (std::size_t i = 0; i < body_tables.size(); ++i) {
    const Table& t = body_tables[i];
    vehicle::Body b;
    b.name = t.string("name");
    if (b.name.empty()) t.fail("name", "must not be empty");
    if (by_name.count(b.name)) t.fail("name", fmt::format("body name '{}' is used twice", b.name));
    b.mass = t.number("mass_kg", Range{0.0, 1e7, true, false, "kg"});
    const Range inertia{0.0, 1e9, false, false, "kg m^2"};
    b.roll_inertia = t.number("roll_inertia_kg_m2", inertia, 0.0);
    b.pitch_inertia = t.number("pitch_inertia_kg_m2", inertia, 0.0);
    b.yaw_inertia = t.number("yaw_inertia_kg_m2", inertia, 0.0);
    b.centre = read_point(t, "centre_m", 3);
    if (t.has("size_m")) {
      const auto s = t.numbers("size_m", Range{0.0, 100.0, true, false, "m"}, 3, 3);
      b.size = Eigen::Vector3d(s[0], s[1], s[2]);
    }
    const auto dofs =
        t.has("dofs") || !vm.moving_force ? t.strings("dofs") : std::vector<std::string>{};
    for (const auto& d : dofs) {
      auto it = std::find(kDofNames.begin(), kDofNames.end(), d);
      if (it == kDofNames.end())
        t.fail("dofs", fmt::format("unknown DOF '{}'; expected some of {}", d, joined(kDofNames)));
      const auto dof = static_cast<BodyDof>(it - kDofNames.begin());
      if (std::find(b.dofs.begin(), b.dofs.end(), dof) != b.dofs.end())
        t.fail("dofs", fmt::format("DOF '{}' listed twice", d));
      b.dofs.push_back(dof);
    }
    if (!vm.moving_force && b.dofs.empty()) t.fail("dofs", "a body needs at least one DOF");
    auto need = [&](BodyDof d, double inertia, const char* key) {
      if (std::find(b.dofs.begin(), b.dofs.end(), d) != b.dofs.end() && !(inertia > 0.0))
        t.fail(key,
               fmt::format("must be > 0 for the '{}' DOF", kDofNames[static_cast<std::size_t>(d)]));
    };
    need(BodyDof::kRoll, b.roll_inertia, "roll_inertia_kg_m2");
    need(BodyDof::kPitch, b.pitch_inertia, "pitch_inertia_kg_m2");
    need(BodyDof::kYaw, b.yaw_inertia, "yaw_inertia_kg_m2");
    t.finish();
    by_name[b.name] = static_cast<int>(i);
    order.push_back(b.name);
    vm.bodies.push_back(std::move(b));
  }
  if (!vm.moving_force && vm.bodies.empty())
    table.fail("bodies", "a multibody vehicle needs at least one [[bodies]] table");

  const auto susp_tables = table.tables("suspensions");
  if (vm.moving_force && !susp_tables.empty())
    table.fail("suspensions", "a moving_force vehicle has no suspensions");
  for (const Table& t : susp_tables) {
    vehicle::Suspension s;
    s.body_upper = body_index(t, "upper", by_name, order);
    s.body_lower = body_index(t, "lower", by_name, order);
    if (s.body_upper == s.body_lower) t.fail("lower", "must differ from 'upper'");
    s.position = read_point(t, "position_m", 3);
    s.kz = stiffness(t, "kz_N_m");
    s.cz = damping(t, "cz_N_s_m");
    s.ky = stiffness(t, "ky_N_m");
    s.cy = damping(t, "cy_N_s_m");
    if (s.kz == 0.0 && s.cz == 0.0 && s.ky == 0.0 && s.cy == 0.0)
      t.fail("kz_N_m",
             "all of kz_N_m, cz_N_s_m, ky_N_m, cy_N_s_m are zero: the suspension does nothing");
    t.finish();
    vm.suspensions.push_back(s);
  }

  const auto tyre_tables = table.tables("tyres");
  if (tyre_tables.empty()) table.fail("tyres", "a vehicle needs at least one [[tyres]] table");
  for (std::size_t i = 0; i < tyre_tables.size(); ++i) {
    const Table& t = tyre_tables[i];
    vehicle::Tyre ty;
    ty.name = t.string("name", fmt::format("tyres[{}]", i));
    // Tyre names head the history CSV's force columns.
    if (auto why = csv_header_problem(ty.name); !why.empty()) t.fail("name", why);
    ty.position = read_point(t, "position_m", 2);
    ty.radius = t.number("radius_m", Range{0.0, 5.0, true, false, "m"}, 0.5);
    ty.width = t.number("width_m", Range{0.0, 5.0, true, false, "m"}, 0.3);
    if (vm.moving_force) {
      vm.constant_load.push_back(t.number("load_N", Range::closed(0.0, 1e8, "N")));
      if (t.has("body")) ty.body = body_index(t, "body", by_name, order);
    } else {
      ty.body = body_index(t, "body", by_name, order);
      ty.kz = t.number("kz_N_m", Range{0.0, 1e12, true, false, "N/m"});
      ty.cz = damping(t, "cz_N_s_m");
      ty.ky = stiffness(t, "ky_N_m");
      ty.cy = damping(t, "cy_N_s_m");
    }
    t.finish();
    vm.tyres.push_back(std::move(ty));
  }
  return vm;
}

}  // namespace

vehicle::VehicleModel read_vehicle(const Table& table) {
  vehicle::VehicleModel vm;
  if (table.has("preset")) {
    for (const char* key : {"type", "bodies", "suspensions", "tyres"})
      if (table.has(key))
        table.fail(key, fmt::format(
                            "cannot be combined with 'preset'; edit a copy of the preset instead"));
    const std::string name = table.string("preset");
    if (!valid_preset_name(name))
      table.fail("preset",
                 fmt::format("'{}' is not a preset name (letters a-z, digits, '-', '_')", name));
    std::filesystem::path path;
    try {
      path = preset_path(name);
    } catch (const Error& e) {
      table.fail("preset", e.what());
    }
    if (!std::filesystem::exists(path))
      table.fail("preset", fmt::format("unknown vehicle preset '{}'; the presets are: {}", name,
                                       joined(available_presets())));
    vm = load_vehicle_preset(name);
    if (table.has("name")) vm.name = table.string("name");
    return vm;
  }
  vm = read_model(table);
  try {
    (void)vehicle::assemble(vm);
  } catch (const InputError& e) {
    throw InputError(table.location(), table.path(), e.what());
  } catch (const SolverError& e) {
    throw InputError(table.location(), table.path(), e.what());
  }
  return vm;
}

vehicle::VehicleModel load_vehicle_preset(const std::string& name) {
  if (!valid_preset_name(name))
    throw InputError(fmt::format("'{}' is not a vehicle preset name", name));
  const std::filesystem::path path =
      data_file(std::filesystem::path("scenes") / "vehicles" / (name + ".toml"));
  const auto doc = scene::Document::load(path);
  const Table root = doc->root();
  const Table v = root.table("vehicle");
  if (v.has("preset")) v.fail("preset", "a preset file cannot refer to another preset");
  if (!v.has("sources")) v.fail("sources", "a preset must list its sources (sources = [\"...\"])");
  vehicle::VehicleModel vm = read_vehicle(v);
  v.finish();
  root.finish();
  return vm;
}

}  // namespace vbi::simulation
