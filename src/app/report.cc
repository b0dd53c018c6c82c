#include "app/report.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "io/distributions.h"
#include "sys/files.h"

namespace basereact {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The page's style: tables with a sticky header, thumbnails in a wrapping row.
constexpr char kStyle[] = R"CSS(
body{font:14px/1.4 "DejaVu Sans",sans-serif;margin:1em 2em;color:#222;background:#fff}
h1{font-size:1.6em;margin:.2em 0}h2{font-size:1.25em;margin:1.6em 0 .4em;border-bottom:1px solid #ccc}
h3{font-size:1.05em;margin:1em 0 .3em}nav{columns:16em;font-size:.92em}nav a{display:block}
table{border-collapse:collapse;margin:.3em 0;font-size:.92em}
th,td{border:1px solid #ccc;padding:2px 6px;text-align:left;vertical-align:top}
th{background:#eef;cursor:pointer;user-select:none;position:sticky;top:0}
th[aria-sort=ascending]::after{content:" \25B2"}th[aria-sort=descending]::after{content:" \25BC"}
td.n{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}td.r,td.s{white-space:nowrap}
td.ok{color:#070}td.bad{color:#b00;font-weight:bold;max-width:40em}tr.notok{background:#fee}
.figs{display:flex;flex-wrap:wrap;gap:8px}figure{margin:0}figcaption{font-size:.85em;color:#555}
.figs img{width:300px;height:auto;border:1px solid #ddd}.figs img.wide{width:450px}
details{margin:.4em 0}summary{cursor:pointer}.muted{color:#666}
)CSS";

// The page's script: draws the inlined data (D) and sorts a table when its header is clicked
// (the ascending order, or the descending one when the rows already are in ascending order;
// missing values last either way).
constexpr char kScript[] = R"JS(
(() => {
'use strict';
const D = JSON.parse(document.getElementById('data').textContent);
function h(tag, props, ...kids) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(props || {})) {
    if (k === 'class') e.className = v; else e.setAttribute(k, v);
  }
  for (const c of kids) if (c !== null && c !== undefined) e.append(c);
  return e;
}
const num = v => (v === null || v === undefined) ? NaN : Number(v);
function fmt(v, d) {
  const x = num(v);
  if (Number.isNaN(x)) return '\u2013';
  if (!Number.isFinite(x)) return x > 0 ? '\u221e' : '\u2212\u221e';
  const r = Number(x.toPrecision(d)), a = Math.abs(r);
  return a !== 0 && (a >= 1e6 || a < 1e-3) ? r.toExponential(d - 1) : String(r);
}
function key(t, v) {
  if (t === 'n') return num(v);
  if (Array.isArray(v)) return String(v[0]);
  return v === null || v === undefined ? '' : String(v);
}
const missing = (t, k) => t === 'n' ? Number.isNaN(k) : k === '';
function sortBy(tb, cols, c) {
  const body = tb.tBodies[0], trs = [...body.rows], t = cols[c].t;
  const order = dir => trs.map((tr, i) => ({tr, i, k: key(t, tr.values[c])})).sort((x, y) => {
    const mx = missing(t, x.k), my = missing(t, y.k);
    if (mx || my) return mx === my ? x.i - y.i : (mx ? 1 : -1);
    const d = t === 'n' ? x.k - y.k : x.k.localeCompare(y.k);
    return dir * d || x.i - y.i;
  }).map(o => o.tr);
  let next = order(1), dir = 'ascending';
  if (next.every((tr, i) => tr === trs[i])) { next = order(-1); dir = 'descending'; }
  for (const th of tb.tHead.rows[0].cells) th.removeAttribute('aria-sort');
  tb.tHead.rows[0].cells[c].setAttribute('aria-sort', dir);
  body.append(...next);
}
function cell(col, v) {
  const td = h('td');
  if (col.t === 'n') {
    td.className = 'n';
    td.textContent = fmt(v, col.d);
    if (v !== null) td.title = String(v);
  } else if (col.t === 'st') {
    td.textContent = v[1] ? v[0] + ': ' + v[1] : v[0];
    td.className = v[0] === 'ok' ? 'ok' : 'bad';
  } else if (col.t === 'r') {
    td.className = 'r';
    if (Array.isArray(v)) td.append(h('a', {href: v[1]}, v[0])); else td.textContent = v;
  } else {
    td.className = 's';
    td.textContent = v === null ? '' : v;
  }
  return td;
}
function table(T) {
  const tb = h('table', {class: 'sortable'}), head = h('tr'), body = h('tbody');
  T.cols.forEach((c, i) => {
    const th = h('th', {tabindex: '0', title: 'sort by ' + c.h}, c.h);
    th.addEventListener('click', () => sortBy(tb, T.cols, i));
    th.addEventListener('keydown', e => { if (e.key === 'Enter') sortBy(tb, T.cols, i); });
    head.append(th);
  });
  const st = T.cols.findIndex(c => c.t === 'st');
  for (const r of T.rows) {
    const tr = h('tr', st >= 0 && r[st][0] !== 'ok' ? {class: 'notok'} : null);
    tr.values = r;
    T.cols.forEach((c, i) => tr.append(cell(c, r[i])));
    body.append(tr);
  }
  tb.append(h('thead', null, head), body);
  return tb;
}
function figures(list) {
  const d = h('div', {class: 'figs'});
  for (const f of list) {
    const img = h('img', {src: f.src, alt: f.caption, loading: 'lazy'});
    if (f.w) { img.width = f.w; img.height = f.h; }
    if (f.wide) img.className = 'wide';
    d.append(h('figure', null, h('a', {href: f.href || f.src}, img), h('figcaption', null, f.caption)));
  }
  return d;
}
const main = document.getElementById('main'), nav = h('nav');
main.append(h('p', null, D.summary), nav);
if (D.not_ok.rows.length) {
  main.append(h('h2', {id: 'not-ok'}, 'Runs not ok (' + D.not_ok.rows.length + ')'), table(D.not_ok));
  nav.append(h('a', {href: '#not-ok'}, 'Runs not ok'));
}
D.groups.forEach((g, i) => {
  const id = 'g' + i;
  nav.append(h('a', {href: '#' + id}, g.title));
  main.append(h('h2', {id}, g.title));
  if (g.dist) {
    main.append(h('h3', null, 'Over ' + g.seeds + ' seeds'), table(g.dist));
    if (g.boxes.length) main.append(figures(g.boxes));
    const det = h('details', null, h('summary', null, 'Every run (' + g.runs.rows.length + ')'));
    det.append(table(g.runs));
    main.append(det);
  } else {
    main.append(table(g.runs));
  }
  const first = g.dist ? ' (the first seed)' : '';
  if (g.plots.length) main.append(h('h3', null, 'Plots' + first), figures(g.plots));
  if (g.lapses.length) main.append(h('h3', null, 'Time-lapse' + first), figures(g.lapses));
  if (g.station.length) main.append(h('h3', null, 'Station'), figures(g.station));
});
if (D.other.length) {
  main.append(h('h2', {id: 'other'}, 'Other figures'), figures(D.other));
  nav.append(h('a', {href: '#other'}, 'Other figures'));
}
})();
)JS";

std::string HtmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// A number for the page: null when absent or NaN, "Infinity" / "-Infinity" (which the script's
// Number() reads) for the infinities JSON cannot hold.
json Num(std::optional<double> v) {
  if (!v || std::isnan(*v)) return nullptr;
  if (std::isinf(*v)) return *v > 0 ? "Infinity" : "-Infinity";
  return *v;
}

json Column(const std::string& header, const std::string& type, int digits = 4) {
  json c = {{"h", header}, {"t", type}};
  if (type == "n") c["d"] = digits;
  return c;
}

// A scenario and sweep point as the bench's figures name them: "<scenario>[-p<k>]".
std::string PointName(const std::string& scenario, int point) {
  return point ? fmt::format("{}-p{}", scenario, point) : scenario;
}

// A sweep text without its realism.seed assignment (a Monte Carlo run's seed).
std::string WithoutSeed(const std::string& sweep) {
  std::vector<std::string> kept;
  std::stringstream in(sweep);
  std::string part;
  while (std::getline(in, part, ';')) {
    part.erase(0, part.find_first_not_of(' '));
    if (!part.empty() && part.rfind("realism.seed=", 0) != 0) kept.push_back(part);
  }
  return fmt::format("{}", fmt::join(kept, "; "));
}

// Width and height of a PNG (its IHDR), or 0 x 0 for another file.
std::pair<int, int> PngSize(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  unsigned char b[24] = {};
  if (!in.read(reinterpret_cast<char*>(b), sizeof b) || b[1] != 'P' || b[2] != 'N' || b[3] != 'G') {
    return {0, 0};
  }
  auto be32 = [&](int i) { return (b[i] << 24) | (b[i + 1] << 16) | (b[i + 2] << 8) | b[i + 3]; };
  return {be32(16), be32(20)};
}

// The figures of the page: each image once, its size counted.
class FigureIndex {
 public:
  FigureIndex(const fs::path& out, ReportFiles* files) : out_(out), files_(files) {}

  // The image `file` (if it exists and was not shown yet) as a figure of the page; `wide`:
  // drawn larger (time-lapses). Its SVG twin, when there is one, is what the figure links to.
  void Add(const fs::path& file, const std::string& caption, bool wide, json* list) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) return;
    const std::string id = fs::weakly_canonical(file, ec).string();
    if (!shown_.insert(id).second) return;
    json f = {{"src", RelativeUrl(file, out_)}, {"caption", caption}};
    const auto [w, h] = PngSize(file);
    if (w > 0 && h > 0) {
      const int width = wide ? 450 : 300;  // the CSS width of thumbnails (px)
      f["w"] = width;
      f["h"] = static_cast<int>(std::lround(static_cast<double>(h) * width / w));
    }
    fs::path svg = file;
    svg.replace_extension(".svg");
    if (fs::is_regular_file(svg, ec)) f["href"] = RelativeUrl(svg, out_);
    if (wide) f["wide"] = true;
    if (files_) {
      ++files_->images;
      files_->image_bytes += fs::file_size(file, ec);
    }
    list->push_back(f);
  }

  // The PNGs directly in `dir` whose stem starts with one of `prefixes`, in the order of the
  // prefixes and then by name (all, by name, when `prefixes` is empty), captioned
  // "<caption_prefix><stem>".
  void AddDirectory(const fs::path& dir, const std::vector<std::string>& prefixes,
                    const std::string& caption_prefix, json* list) {
    const std::vector<fs::path> files = Pngs(dir);
    for (const std::string& p : prefixes.empty() ? std::vector<std::string>{""} : prefixes) {
      for (const fs::path& f : files) {
        const std::string stem = f.stem().string();
        if (stem.rfind(p, 0) == 0) Add(f, caption_prefix + stem, false, list);
      }
    }
  }

  // The PNGs directly in `dir`, sorted by name (none when it is not a directory).
  static std::vector<fs::path> Pngs(const fs::path& dir) {
    std::vector<fs::path> out;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return out;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      if (e.is_regular_file() && e.path().extension() == ".png") out.push_back(e.path());
    }
    std::sort(out.begin(), out.end());
    return out;
  }

  // Files in `dir` are not "other figures" (ShownOrClaimed).
  void Claim(const fs::path& dir) {
    std::error_code ec;
    claimed_.push_back(fs::weakly_canonical(dir, ec).string() + "/");
  }

  bool ShownOrClaimed(const fs::path& file) const {
    std::error_code ec;
    const std::string id = fs::weakly_canonical(file, ec).string();
    for (const std::string& d : claimed_) {
      if (id.rfind(d, 0) == 0) return true;
    }
    return shown_.count(id) > 0;
  }

 private:
  fs::path out_;
  ReportFiles* files_;
  std::set<std::string> shown_;
  std::vector<std::string> claimed_;  // directories, with a trailing '/'
};

// One scenario, sweep point (and assignments) and base: its rows in run-list order.
struct Group {
  std::string scenario, base, sweep;
  int point = 0;
  std::vector<const ResultRow*> rows;
};

std::vector<Group> GroupRows(const std::vector<ResultRow>& rows) {
  std::vector<Group> groups;
  std::map<std::string, size_t> index;
  for (const ResultRow& r : rows) {
    // the sweep too: reproduce's runs of one scenario differ by their assignments, not point
    const std::string key =
        fmt::format("{}|{}|{}|{}", r.scenario, r.point, WithoutSeed(r.sweep), r.base);
    if (!index.count(key)) {
      index[key] = groups.size();
      groups.push_back({r.scenario, r.base, WithoutSeed(r.sweep), r.point, {}});
    }
    groups[index[key]].rows.push_back(&r);
  }
  return groups;
}

// As results.md ranks them: ok runs by ∫G (ties by strategy), then the others in run order.
void Rank(std::vector<const ResultRow*>* rows) {
  std::stable_sort(rows->begin(), rows->end(), [](const ResultRow* a, const ResultRow* b) {
    const bool oa = a->status == "ok", ob = b->status == "ok";
    if (oa != ob) return oa;
    if (!oa) return a->id < b->id;
    const double ga = a->Value("cost_integral").value_or(INFINITY),
                 gb = b->Value("cost_integral").value_or(INFINITY);
    return ga != gb ? ga < gb : a->strategy < b->strategy;
  });
}

bool Any(const std::vector<const ResultRow*>& rows, const std::string& column) {
  return std::any_of(rows.begin(), rows.end(),
                     [&](const ResultRow* r) { return r->Value(column).has_value(); });
}

json RunCell(const ResultRow& r, const std::map<int, fs::path>& dirs, const fs::path& out) {
  auto d = dirs.find(r.id);
  if (d == dirs.end()) return r.name;
  return json::array({r.name, RelativeUrl(d->second, out) + "/"});
}

// The table of a group's runs, ranked; `seeded`: a seed column, the gain over unoptimized
// paired by seed.
json RunsTable(std::vector<const ResultRow*> rows, bool seeded, const std::map<int, fs::path>& dirs,
               const fs::path& out) {
  Rank(&rows);
  std::map<std::optional<long>, double> reference;  // unoptimized's ∫G by seed
  for (const ResultRow* r : rows) {
    if (r->planner == "unoptimized" && r->status == "ok" && r->Value("cost_integral")) {
      reference[r->seed] = *r->Value("cost_integral");
    }
  }
  const bool effort = Any(rows, "added_mass"), station = Any(rows, "station_peak_ug");
  json cols = {Column("rank", "n"), Column("strategy", "s")};
  if (seeded) cols.push_back(Column("seed", "n"));
  for (json c :
       {Column("status", "st"), Column("∫G dt (N² s)", "n"), Column("unoptimized / this", "n", 3),
        Column("peak F (N)", "n"), Column("peak M (N m)", "n"), Column("max path err (m)", "n", 2),
        Column("maneuver (s)", "n")}) {
    cols.push_back(c);
  }
  if (effort) cols.push_back(Column("added mass (kg)", "n", 3));
  if (effort) cols.push_back(Column("saturated ticks", "n"));
  if (station) {
    for (const char* h : {"peak µg", "band margin (dB)", "transient margin (dB)", "complies"}) {
      cols.push_back(Column(h, h == std::string("complies") ? "s" : "n", 3));
    }
  }
  cols.push_back(Column("run", "r"));
  json table = {{"cols", cols}, {"rows", json::array()}};
  int rank = 0;
  for (const ResultRow* r : rows) {
    const bool ok = r->status == "ok";
    const std::optional<double> g = r->Value("cost_integral");
    std::optional<double> ratio;
    if (ok && g && reference.count(r->seed)) ratio = reference[r->seed] / *g;  // inf for ∫G = 0
    json row = json::array(
        {ok ? json(++rank) : json(nullptr), r->strategy.empty() ? r->planner : r->strategy});
    if (seeded) row.push_back(r->seed ? json(*r->seed) : json(nullptr));
    for (json v : {json::array({r->status, r->reason}), Num(g), Num(ratio),
                   Num(r->Value("peak_force")), Num(r->Value("peak_moment")),
                   Num(r->Value("max_path_err")), Num(r->Value("maneuver_time"))}) {
      row.push_back(v);
    }
    if (effort) row.push_back(Num(r->Value("added_mass")));
    if (effort) row.push_back(Num(r->Value("saturated_ticks")));
    if (station) {
      row.push_back(Num(r->Value("station_peak_ug")));
      row.push_back(Num(r->Value("station_band_margin_db")));
      row.push_back(Num(r->Value("station_transient_margin_db")));
      const std::optional<double> c = r->Value("station_compliant");
      row.push_back(c ? (*c > 0 ? "yes" : "no") : "");
    }
    row.push_back(RunCell(*r, dirs, out));
    table["rows"].push_back(row);
  }
  return table;
}

// A Monte Carlo group's distributions, one row per planner, by median ∫G (no ok run: last).
json DistributionTable(std::vector<const PlannerDistribution*> ds) {
  std::stable_sort(ds.begin(), ds.end(), [](const auto* a, const auto* b) {
    const double ma = a->ok ? a->cost_integral.median : INFINITY,
                 mb = b->ok ? b->cost_integral.median : INFINITY;
    return ma < mb;
  });
  json cols = json::array();
  for (const char* h : {"planner", "ok", "runs", "median ∫G dt (N² s)", "p90 ∫G", "worst ∫G",
                        "gain median", "gain p10", "gain worst", "saturated", "residual median"}) {
    const std::string s = h;
    cols.push_back(Column(s, s == "planner" ? "s" : "n", s.rfind("gain", 0) == 0 ? 3 : 4));
  }
  json rows = json::array();
  for (const PlannerDistribution* d : ds) {
    auto n = [](double v, int count) { return count > 0 ? Num(v) : json(nullptr); };
    rows.push_back(json::array({d->planner, d->ok, d->runs, n(d->cost_integral.median, d->ok),
                                n(d->cost_integral.p90, d->ok), n(d->cost_integral.worst, d->ok),
                                n(d->gain.median, d->gain.pairs), n(d->gain.p10, d->gain.pairs),
                                n(d->gain.worst, d->gain.pairs), d->saturated,
                                n(d->residual.median, d->residual.n)}));
  }
  return {{"cols", cols}, {"rows", rows}};
}

// The figures of group `g`: its overlaid plots, time-lapses, box plot and station spectra.
void GroupFigures(const Group& g, const std::map<int, fs::path>& dirs, const fs::path& figures,
                  FigureIndex* index, json* group) {
  const std::string point = PointName(g.scenario, g.point), name = point + "-" + g.base;
  json plots = json::array(), lapses = json::array(), boxes = json::array(),
       station = json::array();
  for (const char* stem : {"cost", "reaction", "ee_accel"}) {
    index->Add(figures / name / (std::string(stem) + ".png"), stem, false, &plots);
  }
  index->AddDirectory(figures / name, {}, "", &plots);
  const std::string lapse = point + "-timelapse-";
  for (const fs::path& f : FigureIndex::Pngs(figures)) {
    const std::string stem = f.stem().string(), tail = "-" + g.base;
    if (stem.rfind(lapse, 0) == 0 && stem.size() > tail.size() &&
        stem.compare(stem.size() - tail.size(), tail.size(), tail) == 0) {
      index->Add(f, "time-lapse: " + stem.substr(lapse.size()), true, &lapses);
    }
  }
  index->Add(figures / (name + "-distribution.png"), "∫G dt over the seeds", true, &boxes);
  for (const ResultRow* r : g.rows) {
    auto d = dirs.find(r->id);
    const std::vector<std::string> kinds = {"spectrum_", "accel_", "settling_"};
    const std::string label = r->strategy.empty() ? r->planner : r->strategy;
    index->AddDirectory(figures / name / ("station-" + r->planner), kinds, label + ": ", &station);
    index->Claim(figures / name / ("station-" + r->planner));  // its other plots: not shown
    if (d != dirs.end()) index->AddDirectory(d->second / "plots", kinds, label + ": ", &station);
  }
  (*group)["plots"] = plots;
  (*group)["lapses"] = lapses;
  (*group)["boxes"] = boxes;
  (*group)["station"] = station;
}

// The runs that are not ok, in run order.
json NotOkTable(const std::vector<ResultRow>& rows, const std::map<int, fs::path>& dirs,
                const fs::path& out) {
  json table = {{"cols", json::array({Column("run", "r"), Column("status", "st")})},
                {"rows", json::array()}};
  for (const ResultRow& r : rows) {
    if (r.status != "ok") {
      table["rows"].push_back(
          json::array({RunCell(r, dirs, out), json::array({r.status, r.reason})}));
    }
  }
  return table;
}

// The page's data: summary, the runs not ok, the groups, the figures no group showed.
json ReportData(const std::vector<ResultRow>& rows, const std::map<int, fs::path>& dirs,
                const fs::path& out, ReportFiles* files) {
  const bool seeded =
      std::any_of(rows.begin(), rows.end(), [](const ResultRow& r) { return r.seed.has_value(); });
  const std::vector<PlannerDistribution> distributions =
      seeded ? Distributions(rows) : std::vector<PlannerDistribution>{};
  const long ok =
      std::count_if(rows.begin(), rows.end(), [](const ResultRow& r) { return r.status == "ok"; });
  json data = {{"summary", fmt::format("{} runs: {} ok, {} not ok.", rows.size(), ok,
                                       static_cast<long>(rows.size()) - ok)},
               {"not_ok", NotOkTable(rows, dirs, out)},
               {"groups", json::array()}};
  FigureIndex index(out, files);
  for (const Group& g : GroupRows(rows)) {
    json group = {
        {"title", g.scenario + (g.sweep.empty() ? "" : " (" + g.sweep + ")") + ", " + g.base},
        {"runs", RunsTable(g.rows, seeded, dirs, out)}};
    if (seeded) {
      std::vector<const PlannerDistribution*> mine;
      int seeds = 0;
      for (const PlannerDistribution& d : distributions) {
        if (d.scenario == g.scenario && d.point == g.point && d.base == g.base) {
          mine.push_back(&d);
          seeds = std::max(seeds, d.runs);
        }
      }
      group["dist"] = DistributionTable(mine);
      group["seeds"] = seeds;
    }
    GroupFigures(g, dirs, out / "figures", &index, &group);
    data["groups"].push_back(group);
  }
  json other = json::array();
  std::error_code ec;
  if (fs::is_directory(out / "figures", ec)) {
    std::vector<fs::path> rest;
    for (const auto& e : fs::recursive_directory_iterator(out / "figures", ec)) {
      if (e.is_regular_file() && e.path().extension() == ".png" &&
          !index.ShownOrClaimed(e.path())) {
        rest.push_back(e.path());
      }
    }
    std::sort(rest.begin(), rest.end());
    for (const fs::path& f : rest) {
      index.Add(f, RelativeUrl(f, out / "figures"), false, &other);
    }
  }
  data["other"] = other;
  return data;
}

}  // namespace

std::string RelativeUrl(const fs::path& path, const fs::path& base) {
  std::error_code ec;
  fs::path rel = fs::relative(path, base, ec);
  if (ec || rel.empty()) rel = path;
  std::string out;
  for (unsigned char c : rel.generic_string()) {
    if (std::isalnum(c) ||
        std::string("-._~/+()").find(static_cast<char>(c)) != std::string::npos) {
      out += static_cast<char>(c);
    } else {
      out += fmt::format("%{:02X}", c);
    }
  }
  return out;
}

std::string ReportHtml(const std::vector<ResultRow>& rows, const std::map<int, fs::path>& dirs,
                       const fs::path& out, const ReportOptions& options, ReportFiles* files) {
  // invalid UTF-8 (a child's output in a reason) replaced, not thrown on
  const std::string data =
      ReportData(rows, dirs, out, files).dump(-1, ' ', false, json::error_handler_t::replace);
  // inside <script>: no '<' at all ("</script>" in a reason must not end the element)
  std::string escaped;
  for (char c : data) escaped += c == '<' ? std::string("\\u003c") : std::string(1, c);
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      "<title>{0}</title>\n<style>{1}</style>\n</head>\n<body>\n<h1>{0}</h1>\n{2}"
      "<div id=\"main\"><noscript>This page draws its tables with JavaScript; the same numbers "
      "are in results.md and results.csv beside it.</noscript></div>\n"
      "<script type=\"application/json\" id=\"data\">{3}</script>\n<script>{4}</script>\n"
      "</body>\n</html>\n",
      HtmlEscape(options.title), kStyle,
      options.intro.empty() ? "" : "<p class=\"muted\">" + HtmlEscape(options.intro) + "</p>\n",
      escaped, kScript);
}

ReportFiles WriteReport(const std::vector<ResultRow>& rows, const std::map<int, fs::path>& dirs,
                        const fs::path& out, const ReportOptions& options) {
  ReportFiles files;
  const std::string html = ReportHtml(rows, dirs, out, options, &files);
  files.page = out / "report.html";
  files.page_bytes = html.size();
  WriteFileAtomically(files.page, html);
  return files;
}

}  // namespace basereact
