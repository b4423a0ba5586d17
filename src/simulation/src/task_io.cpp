#include "vbi/simulation/task_io.h"

#include <fmt/format.h>

#include <fstream>
#include <set>
#include <sstream>

#include "vbi/core/atomic_file.h"
#include "vbi/core/error.h"
#include "vbi/core/version.h"

namespace vbi::simulation {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json vector_json(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

Eigen::VectorXd vector_from(const json& j) {
  const auto v = j.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

std::optional<std::string> read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// FNV-1a, 64 bits (Fowler, Noll, Vo; http://www.isthe.com/chongo/tech/comp/fnv/): a
// fingerprint against mixing up shards, not a cryptographic hash.
struct Fnv {
  std::uint64_t h = 1469598103934665603ULL;
  void add(std::string_view s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 1099511628211ULL;
    }
    h ^= 0xff;  // separates consecutive fields
    h *= 1099511628211ULL;
  }
};

std::string task_file(std::size_t t) { return fmt::format("tasks/task-{:06d}.cbor", t); }

}  // namespace

std::string encode_result(const RealisationResult& r) {
  json j;
  j["seed"] = r.seed;
  json probes = json::object();
  for (const auto& [name, m] : r.probes)
    probes[name] = {m.deflection_min_m,         m.deflection_max_m,        m.velocity_absmax_m_s,
                    m.acceleration_absmax_m_s2, m.deflection_static_min_m, m.daf};
  j["probes"] = probes;
  json vehicles = json::array();
  for (const auto& v : r.vehicles) {
    json events = json::array();
    for (const auto& e : v.events) events.push_back({e.vehicle, e.tyre, e.t_start, e.duration});
    vehicles.push_back({{"name", v.name},
                        {"body", v.body_vertical_acceleration_absmax_m_s2},
                        {"losses", v.contact_losses},
                        {"events", events}});
  }
  j["vehicles"] = vehicles;
  j["columns"] = r.history.columns;
  j["rows"] = r.history.rows;
  json frames = json::array();
  for (const auto& f : r.frames) {
    json fv = json::array();
    for (const auto& v : f.vehicles) fv.push_back(vector_json(v));
    frames.push_back({{"t", f.t}, {"bridge", vector_json(f.bridge)}, {"vehicles", fv}});
  }
  j["frames"] = frames;
  j["envelope"] = {{"x", r.envelope.x_m},
                   {"y", r.envelope.y_m},
                   {"every", r.envelope.every_steps},
                   {"w_min", r.envelope.w_min_m},
                   {"w_max", r.envelope.w_max_m},
                   {"a", r.envelope.a_absmax_m_s2}};
  j["dt_s"] = r.dt_s;
  j["steps"] = r.steps;
  j["unsettled"] = r.unsettled_contact_steps;
  const std::vector<std::uint8_t> bytes = json::to_cbor(j);
  return std::string(bytes.begin(), bytes.end());
}

RealisationResult decode_result(const std::string& bytes, const std::string& what) {
  RealisationResult r;
  try {
    const json j = json::from_cbor(bytes);
    r.seed = j.at("seed").get<unsigned>();
    // Not a structured binding: clang 14 cannot capture one in the lambda below.
    for (const auto& item : j.at("probes").items()) {
      const json& m = item.value();
      auto num = [&m](std::size_t i) {
        return m.at(i).is_number() ? m.at(i).get<double>() : std::nan("");
      };
      ProbeMaxima p;
      p.deflection_min_m = num(0);
      p.deflection_max_m = num(1);
      p.velocity_absmax_m_s = num(2);
      p.acceleration_absmax_m_s2 = num(3);
      p.deflection_static_min_m = num(4);
      p.daf = num(5);
      r.probes[item.key()] = p;
    }
    for (const auto& v : j.at("vehicles")) {
      VehicleOutcome o;
      o.name = v.at("name").get<std::string>();
      o.body_vertical_acceleration_absmax_m_s2 = v.at("body").get<double>();
      o.contact_losses = v.at("losses").get<int>();
      for (const auto& e : v.at("events"))
        o.events.push_back({e.at(0).get<std::string>(), e.at(1).get<std::string>(),
                            e.at(2).get<double>(), e.at(3).get<double>()});
      r.vehicles.push_back(std::move(o));
    }
    r.history.columns = j.at("columns").get<std::vector<std::string>>();
    r.history.rows = j.at("rows").get<std::vector<std::vector<double>>>();
    for (const auto& f : j.at("frames")) {
      FrameRecord fr;
      fr.t = f.at("t").get<double>();
      fr.bridge = vector_from(f.at("bridge"));
      for (const auto& v : f.at("vehicles")) fr.vehicles.push_back(vector_from(v));
      r.frames.push_back(std::move(fr));
    }
    const json& e = j.at("envelope");
    r.envelope.x_m = e.at("x").get<std::vector<double>>();
    r.envelope.y_m = e.at("y").get<double>();
    r.envelope.every_steps = e.at("every").get<long>();
    r.envelope.w_min_m = e.at("w_min").get<std::vector<double>>();
    r.envelope.w_max_m = e.at("w_max").get<std::vector<double>>();
    r.envelope.a_absmax_m_s2 = e.at("a").get<std::vector<double>>();
    r.dt_s = j.at("dt_s").get<double>();
    r.steps = j.at("steps").get<long>();
    r.unsettled_contact_steps = j.at("unsettled").get<long>();
  } catch (const json::exception& e) {
    throw Error(fmt::format("{}: not a vbi task result ({})", what, e.what()));
  }
  return r;
}

std::string study_fingerprint(const StudySpec& study, const StudyOptions& options) {
  Fnv f;
  f.add(kVersion);
  std::set<fs::path> files{study.scene_file};
  for (const auto& c : study.cases) files.insert(c.scene_file);
  for (const auto& p : files) {
    f.add(p.filename().string());
    f.add(read_file(p).value_or("<unreadable>"));
  }
  for (const auto& c : study.cases) {
    const CaseSpec e = effective_case(c, options);
    f.add(e.name);
    f.add(std::to_string(e.monte_carlo.realisations));
    f.add(e.monte_carlo.first_seed ? std::to_string(*e.monte_carlo.first_seed) : "-");
    f.add(e.analysis.representation == Representation::kModal ? "modal" : "full");
  }
  f.add(options.render ? "frames" : "no-frames");
  return fmt::format("{:016x}", f.h);
}

void write_shard(const fs::path& dir, const StudySpec& study, const StudyOptions& options,
                 std::size_t total_tasks,
                 const std::vector<std::pair<std::size_t, const RealisationResult*>>& done) {
  json tasks = json::array();
  for (const auto& [t, r] : done) {
    write_file_atomic(dir / task_file(t), encode_result(*r));
    tasks.push_back(t);
  }
  json names = json::array();
  for (const auto& task : study_tasks(study, options))
    names.push_back({study.cases[task.case_index].name, task.realisation});
  json m = {
      {"vbi_version", kVersion},
      {"scene", options.scene_display.empty() ? study.scene_file.string() : options.scene_display},
      {"scene_path", fs::absolute(study.scene_file).string()},
      {"fingerprint", study_fingerprint(study, options)},
      {"shard", {options.shard_index, options.shard_count}},
      {"tasks_total", total_tasks},
      {"task_names", names},
      {"tasks", tasks},
      {"options",
       {{"realisations", options.realisations_override},
        {"representation", options.representation_override},
        {"render", options.render}}}};
  write_file_atomic(dir / "shard.json", m.dump(1) + "\n");
}

json read_shard_manifest(const fs::path& dir) {
  const auto text = read_file(dir / "shard.json");
  if (!text)
    throw InputError(
        fmt::format("{}: not a shard folder (no shard.json; make one with "
                    "`vbi run SCENE --shard K/N --out {}`)",
                    dir.string(), dir.string()));
  try {
    json m = json::parse(*text);
    for (const char* key : {"vbi_version", "scene", "scene_path", "fingerprint", "shard",
                            "tasks_total", "tasks", "options"})
      if (!m.contains(key)) throw InputError(fmt::format("shard.json has no \"{}\"", key));
    return m;
  } catch (const json::exception& e) {
    throw InputError(
        fmt::format("{}/shard.json: not a shard manifest ({})", dir.string(), e.what()));
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}/shard.json: {}", dir.string(), e.what()));
  }
}

TaskExecutor shard_reader(const std::vector<fs::path>& dirs, const StudySpec& study,
                          const StudyOptions& options) {
  const std::string fingerprint = study_fingerprint(study, options);
  const std::size_t total = study_tasks(study, options).size();
  std::vector<fs::path> source(total);  // the shard each task comes from
  std::optional<json> first_shard;
  for (const auto& d : dirs) {
    const json m = read_shard_manifest(d);
    if (m["vbi_version"] != kVersion)
      throw InputError(
          fmt::format("{}: made by vbi {}, this is vbi {}: shards of one run come "
                      "from one version",
                      d.string(), m["vbi_version"].get<std::string>(), kVersion));
    if (m["fingerprint"] != fingerprint || m["tasks_total"].get<std::size_t>() != total)
      throw InputError(fmt::format(
          "{}: the shard comes from a different scene or options (scene {}, fingerprint {}; "
          "expected {}): re-run it, or merge it with its own shards",
          d.string(), m["scene"].get<std::string>(), m["fingerprint"].get<std::string>(),
          fingerprint));
    if (first_shard && (*first_shard)["shard"][1] != m["shard"][1])
      throw InputError(fmt::format("{}: shard {}/{} does not belong with shard {}/{}", d.string(),
                                   m["shard"][0].get<int>(), m["shard"][1].get<int>(),
                                   (*first_shard)["shard"][0].get<int>(),
                                   (*first_shard)["shard"][1].get<int>()));
    if (!first_shard) first_shard = m;
    for (const auto& t : m["tasks"]) {
      const auto i = t.get<std::size_t>();
      if (i >= total) throw InputError(fmt::format("{}: task {} out of range", d.string(), i));
      if (!source[i].empty())
        throw InputError(
            fmt::format("task {} is in two shards, {} and {}", i, source[i].string(), d.string()));
      source[i] = d;
    }
  }
  const auto names = study_tasks(study, options);
  for (std::size_t t = 0; t < total; ++t)
    if (source[t].empty())
      throw InputError(fmt::format(
          "no shard holds task {} (case {}, realisation {}); shards given: {}; is one missing?", t,
          study.cases[names[t].case_index].name, names[t].realisation, dirs.size()));
  return [source](const std::vector<StudyTask>&, const RunTaskFn&,
                  std::vector<RealisationResult>& results) {
    for (std::size_t t = 0; t < source.size(); ++t) {
      const fs::path file = source[t] / task_file(t);
      const auto bytes = read_file(file);
      if (!bytes) throw Error(fmt::format("{}: cannot read the task's result", file.string()));
      results[t] = decode_result(*bytes, file.string());
    }
  };
}

}  // namespace vbi::simulation
