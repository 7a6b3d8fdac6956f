// ReportData -> one HTML page (templates/report.html.mustache), inline CSS
// and SVG only. Numbers are formatted here, text is escaped by the
// template's {{ }} (report::escape), plots are svg_plot's SVG ({{{ }}}).
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <kainjow/mustache.hpp>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include "upright/svg_plot.hpp"
#include "upright/report.hpp"

namespace upright::report {

namespace {

using kainjow::mustache::data;
using kainjow::mustache::mustache;

std::string cell_class(const std::string& status) {
  if (status == "passed") return "pass";
  if (status == "failed") return "fail";
  return "skip";
}

std::string num(double v, int digits = 4) { return fmt::format("{:.{}g}", v, digits); }

template <class T, class F>
data list_of(const std::vector<T>& items, F fill) {
  data list{data::type::list};
  for (const T& item : items) list.push_back(fill(item));
  return list;
}

// A section's object, or false (the template's {{^name}} branch).
data or_false(bool present, const data& object) { return present ? object : data(false); }

data header_data(const ReportData& d) {
  data h;
  h.set("robot", d.robot);
  h.set("spec_path", d.spec_path);
  h.set("spec_sha256", d.spec_sha256);
  h.set("design_path", d.design_path);
  h.set("tool_version", d.tool_version);
  h.set("stages", list_of(d.stages, [](const Stage& s) {
          data row;
          row.set("name", s.name);
          row.set("class", cell_class(s.status));
          row.set("status", s.status);
          row.set("seconds", fmt::format("{:.2f}", s.seconds));
          row.set("detail", s.detail);
          return row;
        }));
  h.set("spec_summary", d.spec_summary);
  h.set("has_achievable", !d.achievable.empty());
  h.set("achievable", d.achievable);
  return h;
}

std::string bode_plots(const std::vector<BodePoint>& bode) {
  PlotSeries mag{"|L|", "#236", {}, {}}, phase{"arg L", "#a33", {}, {}}, zero{"0 dB", "#999", {}, {}, true},
      minus180{"-180 deg", "#999", {}, {}, true}, plus180{"+180 deg", "#bbb", {}, {}, true};
  for (const BodePoint& b : bode) {
    mag.x.push_back(b.frequency_hz);
    mag.y.push_back(b.magnitude_db);
    phase.x.push_back(b.frequency_hz);
    phase.y.push_back(b.phase_deg);
  }
  zero.x = {bode.front().frequency_hz, bode.back().frequency_hz};
  zero.y = {0, 0};
  minus180.x = zero.x;
  minus180.y = {-180, -180};
  plus180.x = zero.x;
  plus180.y = {180, 180};
  return svg_plot({"Bode: loop gain magnitude", "frequency Hz", "dB", true}, {mag, zero}) +
         svg_plot({"Bode: loop gain phase", "frequency Hz", "deg", true}, {phase, minus180, plus180});
}

data named_value_row(const NamedValue& v) {
  data row;
  row.set("name", v.name);
  row.set("value", v.value);
  row.set("unit", v.unit);
  return row;
}

void add_gains(const ReportData& d, data& page) {
  page.set("gains", list_of(d.gains, named_value_row));
  page.set("live_tuning_bands", or_false(!d.live_tuning_bands.empty(), data("rows", list_of(d.live_tuning_bands, named_value_row))));
  data margins;
  if (d.margins) {
    margins.set("gain_db", fmt::format("{:.1f}", d.margins->gain_margin_db));
    margins.set("phase_deg", fmt::format("{:.1f}", d.margins->phase_margin_deg));
    margins.set("delay_ms", fmt::format("{:.2f}", d.margins->delay_margin_ms));
    margins.set("crossover_hz", fmt::format("{:.2f}", d.margins->crossover_hz));
  }
  page.set("margins", or_false(d.margins.has_value(), margins));
  page.set("bode_plots", or_false(!d.bode.empty(), d.bode.empty() ? data() : data("svg", bode_plots(d.bode))));
}

// Each row's cell per requirement name, in the order the names first appear.
data requirements_data(const std::vector<RequirementRow>& rows) {
  std::vector<std::string> names;
  for (const RequirementRow& r : rows)
    for (const RequirementCell& c : r.cells)
      if (std::find(names.begin(), names.end(), c.name) == names.end()) names.push_back(c.name);
  int failed = 0;
  data table;
  table.set("names", list_of(names, [](const std::string& n) { return data(n); }));
  table.set("rows", list_of(rows, [&](const RequirementRow& r) {
              data row;
              row.set("level", r.level);
              row.set("scenario", r.scenario);
              row.set("corner", r.corner);
              row.set("cells", list_of(names, [&](const std::string& n) {
                        auto c = std::find_if(r.cells.begin(), r.cells.end(), [&](const RequirementCell& x) { return x.name == n; });
                        data cell;
                        cell.set("absent", c == r.cells.end());
                        if (c == r.cells.end()) return cell;
                        failed += c->passed ? 0 : 1;
                        cell.set("class", c->passed ? "pass" : "fail");
                        cell.set("label", c->passed ? "pass" : "FAIL");
                        cell.set("text", c->text);
                        return cell;
                      }));
              return row;
            }));
  table.set("runs", std::to_string(rows.size()));
  table.set("failed", std::to_string(failed));
  return table;
}

// One entry per scenario, in the order of first appearance: its three plots.
data scenarios_data(const std::vector<Trace>& traces) {
  const std::map<std::string, std::string> colors = {{"MIL", "#1f5fa8"}, {"SIL", "#e08a00"}, {"PIL", "#2a9d3a"}};
  std::vector<std::string> scenarios;
  for (const Trace& t : traces)
    if (std::find(scenarios.begin(), scenarios.end(), t.scenario) == scenarios.end()) scenarios.push_back(t.scenario);
  return list_of(scenarios, [&](const std::string& scenario) {
    std::vector<PlotSeries> tilt, speed, rate;
    for (const Trace& t : traces) {
      if (t.scenario != scenario) continue;
      const std::string color = colors.count(t.level) ? colors.at(t.level) : "#555";
      const bool dashed = t.level == "SIL";
      tilt.push_back({t.level, color, t.time_s, t.tilt_deg, dashed});
      speed.push_back({t.level, color, t.time_s, t.wheel_speed_rad_s, dashed});
      rate.push_back({t.level, color, t.time_s, t.step_rate_hz, dashed});
    }
    data entry("name", scenario);
    entry.set("svg", svg_plot({"tilt", "time s", "deg"}, tilt) +
                         svg_plot({"wheel speed (mean, relative to body)", "time s", "rad/s"}, speed) +
                         svg_plot({"step rate (mean of both wheels)", "time s", "microsteps/s"}, rate));
    return entry;
  });
}

data fixed_point_row(const FixedPointRow& r) {
  data row;
  row.set("signal", r.signal);
  row.set("block", r.block);
  row.set("lo", num(r.lo));
  row.set("hi", num(r.hi));
  row.set("unit", r.unit);
  row.set("format", r.format);
  row.set("bound", num(r.bound));
  row.set("kind", r.error_kind);
  data measured(false);
  if (r.measured_error) {
    const double ratio = r.bound > 0 ? *r.measured_error / r.bound : (*r.measured_error > 0 ? 1e9 : 0);
    measured = data("error", num(*r.measured_error));
    measured.set("class", ratio <= 1 ? "pass" : "fail");
    measured.set("ratio", fmt::format("{:.3f}", ratio));
  }
  row.set("measured", measured);
  return row;
}

data budget_group(const std::string& title, const std::string& missing, const std::vector<BudgetRow>& rows) {
  data group("title", title);
  group.set("missing", missing);
  group.set("has_rows", !rows.empty());
  group.set("rows", list_of(rows, [](const BudgetRow& b) {
              const double share = b.limit > 0 ? b.used / b.limit : 0;
              data row("what", b.what);
              row.set("used", num(b.used, 6));
              row.set("limit", num(b.limit, 6));
              row.set("unit", b.unit);
              row.set("class", share <= 1 ? "pass" : "fail");
              row.set("width", fmt::format("{:.0f}", std::min(100.0, 100 * share)));
              row.set("share", fmt::format("{:.1f}", 100 * share));
              row.set("detail", b.detail);
              return row;
            }));
  return group;
}

data faults_data(const std::vector<FaultRow>& faults) {
  int passed = 0;
  data table("rows", list_of(faults, [&passed](const FaultRow& f) {
               passed += f.passed ? 1 : 0;
               data row("name", f.name);
               row.set("fault", f.fault);
               row.set("expected", f.expected);
               row.set("class", f.passed ? "pass" : "fail");
               row.set("label", f.passed ? "pass" : "FAIL");
               row.set("summary", f.summary);
               row.set("failed_checks", list_of(f.failed_checks, [](const std::string& c) { return data(c); }));
               return row;
             }));
  table.set("passed", std::to_string(passed));
  table.set("total", std::to_string(faults.size()));
  return table;
}

data traceability_data(const ReportData& d) {
  data table("method", d.traceability_method);
  table.set("rows", list_of(d.traceability, [](const TraceRow& r) {
              std::string list;
              for (const std::string& c : r.constants) list += (list.empty() ? "" : ", ") + c;
              data row("key", r.spec_key);
              row.set("none", r.constants.empty());
              row.set("constants", list);
              return row;
            }));
  return table;
}

data page_data(const ReportData& d) {
  data page = header_data(d);
  add_gains(d, page);
  page.set("requirements", or_false(!d.requirements.empty(), requirements_data(d.requirements)));
  page.set("scenarios", scenarios_data(d.traces));
  page.set("fixed_point", or_false(!d.fixed_point.empty(), data("rows", list_of(d.fixed_point, fixed_point_row))));
  data budgets{data::type::list};
  budgets.push_back(budget_group("Memory (avr-size, stack analysis)", "Memory: not built.", d.memory));
  budgets.push_back(budget_group("Cycles (measured in simavr, PIL closed loop)", "Cycles: not measured.", d.cycles));
  page.set("budgets", budgets);
  page.set("faults", or_false(!d.faults.empty(), faults_data(d.faults)));
  page.set("traceability", or_false(!d.traceability.empty(), traceability_data(d)));
  page.set("has_notes", !d.notes.empty());
  page.set("notes", list_of(d.notes, [](const std::string& n) { return data(n); }));
  return page;
}

std::string read_template(const std::string& name) {
  const std::string path = std::string(UPRIGHT_TEMPLATES_DIR) + "/" + name;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string render_html(const ReportData& d) {
  mustache page(read_template("report.html.mustache"));
  if (!page.is_valid()) throw std::runtime_error("template report.html: " + page.error_message());
  page.set_custom_escape(escape);
  std::string html = page.render(page_data(d));
  if (!page.is_valid()) throw std::runtime_error("template report.html: " + page.error_message());
  return html;
}

void write_report(const std::string& path, const ReportData& data) {
  namespace fs = std::filesystem;
  const std::string html = render_html(data);
  const fs::path target = fs::absolute(path);
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  const fs::path temp = target.parent_path() / fmt::format(".{}.{}.tmp", target.filename().string(), ::getpid());
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out << html;
    out.close();
    if (!out) {
      fs::remove(temp, ec);
      throw std::runtime_error("cannot write " + temp.string());
    }
  }
  fs::rename(temp, target, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw std::runtime_error("cannot rename the report into " + target.string());
  }
}

}  // namespace upright::report
