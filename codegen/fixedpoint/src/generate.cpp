#include "upright/generate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <kainjow/mustache.hpp>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "upright/sha256.hpp"

namespace upright::fixedpoint {

namespace fs = std::filesystem;
using kainjow::mustache::data;
using kainjow::mustache::mustache;

namespace {

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Numbers in the manifest and comments: fixed significant digits, no locale.
std::string num(double x) {
  if (x == 0) return "0";
  return fmt::format("{:.6g}", x);
}

std::string json_string(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    out += c;
  }
  return out;
}

const char* kind_name(ErrorKind k) {
  switch (k) {
    case ErrorKind::exact: return "exact";
    case ErrorKind::free_running: return "free_running";
    case ErrorKind::one_step: return "one_step";
  }
  return "";
}

std::string signal_doc(const Signal& s) {
  std::string doc = fmt::format("{} x 2^-{}, range {}..{} {}", s.format.unit_name, s.format.frac, num(s.lo), num(s.hi),
                                s.si_unit);
  if (s.error > 0) doc += fmt::format(", error <= {} {}", num(s.error), s.si_unit);
  return doc;
}

template <class T, class F>
data list_of(const std::vector<T>& items, F fill) {
  data list{data::type::list};
  for (size_t i = 0; i < items.size(); ++i) {
    data item = fill(items[i]);
    item.set("last", i + 1 == items.size());
    list.push_back(item);
  }
  return list;
}

// A flash table's entries, twelve to a line, for an array initialiser.
std::string table_rows(const std::vector<uint16_t>& entries) {
  std::string out;
  for (size_t i = 0; i < entries.size(); ++i) {
    out += (i == 0 ? "    " : i % 12 == 0 ? "\n    " : " ") + std::to_string(entries[i]) + (i + 1 < entries.size() ? "," : "");
  }
  return out;
}

// Where the files come from and what they are for: the tool, the robot,
// the spec and design they were made from, the actuator.
void set_identity(data& d, const RobotSpec& spec, const FixedPointPlan& plan, const GenerationInfo& info) {
  d.set("tool_version", info.tool_version);
  d.set("robot", spec.name);
  d.set("namespace", robot_identifier(spec.name));
  std::string guard = robot_identifier(spec.name);
  for (char& c : guard) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  d.set("guard", guard);
  d.set("spec_file", json_string(fs::path(spec.source_path).filename().string()));
  d.set("spec_sha256", spec.source_sha256);
  d.set("design_file", json_string(info.design_file));
  d.set("design_sha256", info.design_sha256);
  d.set("rate_hz", num(spec.mcu.control_rate_hz));
  d.set("dc_motor", plan.dc_motor);
  d.set("dc_motor_flag", plan.dc_motor ? "1" : "0");
  d.set("actuator", plan.dc_motor ? "dc_motor" : "stepper");
  d.set("motor_stage_file", plan.dc_motor ? "dc_motor_stage.inc" : "stepper_stage.inc");
  d.set("byte_aligned", plan.byte_aligned ? "true" : "false");
}

// The plan's constants and the atan2's flash tables.
void set_constants_and_tables(data& d, const FixedPointPlan& plan) {
  d.set("constants", list_of(plan.constants, [](const Constant& c) {
          data item;
          item.set("name", c.name);
          item.set("ctype", c.ctype);
          // INT32_MIN cannot be written as a literal; no constant reaches it.
          item.set("value", std::to_string(c.value));
          item.set("comment", c.comment);
          return item;
        }));
  d.set("atan_reciprocal_table", table_rows(plan.atan_reciprocal_table));
  d.set("atan_reciprocal_entries", std::to_string(plan.atan_reciprocal_table.size()));
  d.set("atan_excess_table", table_rows(plan.atan_excess_table));
  d.set("atan_excess_entries", std::to_string(plan.atan_excess_table.size()));
  d.set("atan_error", num(plan.atan_error_rad));
}

// Each run-time gain's band, and the constants the firmware checks SET_PID
// against, after kMaxGainPercent.
void apply_live_tuning_bands(FixedPointPlan& plan, const std::vector<GainBand>& bands) {
  std::vector<Constant> limits;
  for (RuntimeGain& g : plan.runtime_gains) {
    g.low_percent = 0;
    g.high_percent = plan.max_gain_percent;
    for (const GainBand& b : bands)
      if (b.gain == g.field)
        g.low_percent = std::max(b.low_percent, 0), g.high_percent = std::min(b.high_percent, plan.max_gain_percent);
    limits.push_back({"k" + g.name + "LowPercent", "uint8_t", g.low_percent, "SET_PID accepts this percent at least"});
    limits.push_back({"k" + g.name + "HighPercent", "uint8_t", g.high_percent, "and at most"});
  }
  const auto after = std::find_if(plan.constants.begin(), plan.constants.end(),
                                  [](const Constant& c) { return c.name == "kMaxGainPercent"; });
  plan.constants.insert(after == plan.constants.end() ? after : after + 1, limits.begin(), limits.end());
}

// The gains the ground station may scale (MSP SET_PID), up to max_gain_percent.
void set_runtime_gains(data& d, const FixedPointPlan& plan) {
  const double max_scale = plan.max_gain_percent / 100.0;
  d.set("max_gain_percent", std::to_string(plan.max_gain_percent));
  d.set("runtime_gains", list_of(plan.runtime_gains, [max_scale](const RuntimeGain& g) {
          data item;
          item.set("name", g.name);
          item.set("field", g.field);
          item.set("default", num(g.default_value));
          item.set("unit", json_string(g.unit));
          item.set("k", std::to_string(g.default_k));
          item.set("shift", std::to_string(g.shift));
          item.set("si_per_k", num(g.si_per_k));
          item.set("form", g.form);
          item.set("max", num(g.default_value * max_scale));
          item.set("low_percent", std::to_string(g.low_percent));
          item.set("high_percent", std::to_string(g.high_percent));
          return item;
        }));
}

// Every signal's format, range and error bound, the error budgets and the
// places that saturate.
void set_signals(data& d, const FixedPointPlan& plan) {
  for (const Signal& s : plan.signals) d.set(s.name + "_doc", signal_doc(s));
  d.set("signals", list_of(plan.signals, [](const Signal& s) {
          data item;
          item.set("name", s.name);
          item.set("block", s.block);
          item.set("unit", s.si_unit);
          item.set("lo", num(s.lo));
          item.set("hi", num(s.hi));
          item.set("bits", std::to_string(s.format.bits));
          item.set("frac", std::to_string(s.format.frac));
          item.set("base_unit", s.format.unit_name);
          item.set("base_unit_si", num(s.format.unit));
          item.set("error", num(s.error));
          item.set("kind", kind_name(s.kind));
          item.set("saturates", s.saturates ? "true" : "false");
          return item;
        }));
  d.set("budgets", list_of(plan.budgets, [](const Budget& b) {
          data item;
          item.set("signal", b.signal);
          item.set("bound", num(b.bound));
          item.set("budget", num(b.budget));
          item.set("unit", b.si_unit);
          return item;
        }));
  d.set("sites", list_of(plan.saturation_sites, [](const std::string& s) { return data("name", s); }));
}

// The generated files and the static ones beside them, with their sha256.
void set_files(data& d, const GenerationInfo& info) {
  const std::vector<std::string> names{"controller.hpp", "controller.cpp", "params.hpp", "manifest.json"};
  d.set("files", list_of(names, [](const std::string& s) { return data("name", s); }));
  const fs::path statics = static_dir(info.templates_dir);
  d.set("static_files", list_of(static_file_names(), [&statics](const std::string& s) {
          data item("name", s);
          item.set("sha256", sha256_hex(read_text(statics / s)));
          return item;
        }));
}

data template_data(const RobotSpec& spec, const Generation& g, const GenerationInfo& info) {
  data d;
  set_identity(d, spec, g.plan, info);
  set_constants_and_tables(d, g.plan);
  set_runtime_gains(d, g.plan);
  set_signals(d, g.plan);
  set_files(d, info);
  return d;
}

std::string render(const fs::path& dir, const std::string& name, const data& d, const std::string& header) {
  mustache tmpl(read_text(dir / (name + ".mustache")));
  if (!tmpl.is_valid()) throw std::runtime_error(fmt::format("template {}: {}", name, tmpl.error_message()));
  tmpl.set_custom_escape([](const std::string& s) { return s; });  // C++ and JSON, not HTML
  data with_partial = d;
  with_partial.set("header", data(kainjow::mustache::partial([header] { return header; })));
  std::string text = tmpl.render(with_partial);
  if (!tmpl.is_valid()) throw std::runtime_error(fmt::format("template {}: {}", name, tmpl.error_message()));
  return text;
}

}  // namespace

fs::path static_dir(const fs::path& templates_dir) { return templates_dir / "static"; }

const std::vector<std::string>& static_file_names() {
  static const std::vector<std::string> names{"fixed_arith.hpp",    "fixed_arith.cpp",   "cascade_interface.inc",
                                              "cascade_blocks.inc", "stepper_stage.inc", "dc_motor_stage.inc"};
  return names;
}

fs::path static_source(const fs::path& templates_dir) { return static_dir(templates_dir) / "fixed_arith.cpp"; }

std::string robot_identifier(const std::string& robot) {
  std::string id;
  for (char c : robot) id += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  if (id.empty() || std::isdigit(static_cast<unsigned char>(id[0]))) id = "robot_" + id;
  return id;
}

Generation generate(const RobotSpec& spec, const CascadeGains& gains, const GenerationInfo& info,
                    const std::vector<GainBand>& live_tuning_bands) {
  Generation g;
  g.design = make_controller_design(spec, gains);
  g.plan = analyse(spec, g.design);
  apply_live_tuning_bands(g.plan, live_tuning_bands);
  const fs::path dir(info.templates_dir);
  const data d = template_data(spec, g, info);
  const std::string header = read_text(dir / "header.mustache");
  for (const char* name : {"controller.hpp", "controller.cpp", "params.hpp", "manifest.json"})
    g.files.push_back({name, render(dir, name, d, header)});
  return g;
}

void write_generated(const std::string& out_dir, const std::vector<GeneratedFile>& files) {
  const fs::path out = fs::absolute(out_dir);
  fs::create_directories(out.parent_path());
  const fs::path tmp = out.parent_path() / ("." + out.filename().string() + ".new");
  const fs::path old = out.parent_path() / ("." + out.filename().string() + ".old");
  fs::remove_all(tmp);
  fs::remove_all(old);
  fs::create_directory(tmp);
  try {
    if (fs::exists(out))
      for (const auto& entry : fs::directory_iterator(out))
        fs::copy(entry.path(), tmp / entry.path().filename(), fs::copy_options::recursive);
    for (const auto& f : files) {
      std::ofstream o(tmp / f.name, std::ios::binary | std::ios::trunc);
      o << f.text;
      o.close();
      if (!o) throw std::runtime_error("cannot write " + (tmp / f.name).string());
    }
    const bool had_old = fs::exists(out);
    if (had_old) fs::rename(out, old);
    std::error_code ec;
    fs::rename(tmp, out, ec);
    if (ec) {
      if (had_old) fs::rename(old, out);
      throw std::runtime_error("cannot move " + tmp.string() + " to " + out.string() + ": " + ec.message());
    }
    if (had_old) fs::remove_all(old);
  } catch (...) {
    std::error_code ignore;
    fs::remove_all(tmp, ignore);
    throw;
  }
}

std::vector<std::string> stale_files(const std::string& out_dir, const std::vector<GeneratedFile>& files) {
  std::vector<std::string> stale;
  for (const auto& f : files) {
    const fs::path p = fs::path(out_dir) / f.name;
    if (!fs::exists(p) || read_text(p) != f.text) stale.push_back(p.string());
  }
  return stale;
}

}  // namespace upright::fixedpoint
