#include "host/output/study_summary.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "host/core/error.hpp"
#include "host/output/schema.hpp"

namespace cf::h5 {
namespace {

// A root attribute holding a JSON object member name -> hash, in member order.
std::string hashes_json(const std::vector<std::pair<std::string, std::string>>& hashes) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& [name, hash] : hashes) j[name] = hash;
  return j.dump();
}

std::vector<std::pair<std::string, std::string>> read_hashes(const File& f, const std::string& attr) {
  std::vector<std::pair<std::string, std::string>> out;
  if (!f.has_attr("/", attr)) return out;
  const std::string where = f.path().string() + ": attribute " + attr;
  nlohmann::ordered_json j;
  try {
    j = nlohmann::ordered_json::parse(f.attr_string("/", attr));
  } catch (const nlohmann::json::exception& e) {
    throw DataError("h5-schema", where + " is not JSON (" + e.what() + ")");
  }
  if (!j.is_object()) throw DataError("h5-schema", where + " must be a JSON object");
  for (const auto& [name, hash] : j.items()) {
    if (!hash.is_string()) throw DataError("h5-schema", where + ": the value of '" + name + "' is not a string");
    out.emplace_back(name, hash.get<std::string>());
  }
  return out;
}

}  // namespace

std::vector<hsize_t> summary_grid_dims(const StudySummaryRecord& r) {
  std::vector<hsize_t> d{static_cast<hsize_t>(r.steps.size())};
  if (r.axes.empty()) {
    d.push_back(r.grid_a.size());
    d.push_back(r.grid_b.size());
  } else if (r.combine == "zip") {
    d.push_back(r.axes.front().values.size());
  } else {
    for (const StudySummaryAxis& a : r.axes) d.push_back(a.values.size());
  }
  return d;
}

void write_study_summary(File& f, const StudySummaryRecord& r) {
  const std::vector<hsize_t> dims = summary_grid_dims(r);
  const size_t ns = r.steps.size();
  size_t cells = 1;
  for (hsize_t d : dims) cells *= d;
  const size_t nm = ns ? cells / ns : 0;
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("write_study_summary: " + what);
  };
  require(r.t.size() == ns, "t is not one per step");
  for (const auto* g : {&r.frob, &r.frob_A, &r.norm_b, &r.gi}) require(g->size() == cells, "a grid is not ns*na*nb");
  require(r.wavelength.size() == r.wavelength_degree.size() && (r.wavelength.empty() || r.wavelength.size() == cells),
          "the wavelength grids are not ns*na*nb (or both empty)");
  for (const StudySummaryTexture& t : r.textures) {
    for (const auto* g : {&t.corr_plain, &t.corr_area, &t.corr_reverse_plain, &t.corr_reverse_area,
                          &t.flipped_area_fraction, &t.degree})
      require(g->size() == cells, t.name + ": a grid is not ns*na*nb");
    require(t.status.size() == cells && t.selection.size() == 3 * cells, t.name + ": status/selection sizes");
  }
  require(r.triangles.size() % 3 == 0, "triangles are not nf x 3");
  require(r.combine == "product" || r.combine == "zip", "combine is not product or zip");
  if (!r.axes.empty()) {
    if (r.combine == "zip")
      for (const StudySummaryAxis& a : r.axes)
        require(a.values.size() == r.axes.front().values.size(), "zip axes differ");
    require(r.member_names.size() == nm && r.member_dt.size() == nm && r.member_steps.size() == nm * ns,
            "member names/dt/steps are not one per member");
  }

  write_provenance(f, r.command_line, r.omp_threads);
  write_config(f, r.config_toml, r.config_json);
  f.set_attr("/", "study", r.study);
  if (r.axes.empty() || !r.grid_a.empty() || !r.grid_b.empty()) {
    f.write("/grid/a", r.grid_a, {r.grid_a.size()});
    f.write("/grid/b", r.grid_b, {r.grid_b.size()});
  }
  f.write("/steps", r.steps, {ns});
  f.write("/t", r.t, {ns});
  f.set_attr("/", "dt", r.dt);
  f.set_attr("/", "reference_member", r.reference_member);
  f.write("/frob", r.frob, dims);
  f.write("/frob_A", r.frob_A, dims);
  f.write("/norm_b", r.norm_b, dims);
  f.write("/gi", r.gi, dims);
  if (!r.wavelength.empty()) {
    f.write("/wavelength", r.wavelength, dims);
    f.write("/wavelength_degree", r.wavelength_degree, dims);
  }
  for (const StudySummaryTexture& t : r.textures) {
    f.write("/corr/" + t.name + "/plain", t.corr_plain, dims);
    f.write("/corr/" + t.name + "/area", t.corr_area, dims);
    f.write("/corr_reverse/" + t.name + "/plain", t.corr_reverse_plain, dims);
    f.write("/corr_reverse/" + t.name + "/area", t.corr_reverse_area, dims);
    f.write("/map/" + t.name + "/flipped_area_fraction", t.flipped_area_fraction, dims);
    f.write("/map/" + t.name + "/degree", t.degree, dims);
    f.write("/status/" + t.name, status_codes(t.status), dims);
    f.set_attr("/status/" + t.name, "codes", status_codes_legend());
    std::vector<hsize_t> sel = dims;
    sel.push_back(3);
    f.write("/selection/" + t.name, t.selection, sel);
  }
  nlohmann::json members = nlohmann::json::object();
  for (const auto& [name, detail] : r.members) members[name] = nlohmann::json::parse(study_member_detail_json(detail));
  f.write_string("/members_json", members.dump());

  const std::vector<hsize_t> tri_dims{static_cast<hsize_t>(r.triangles.size() / 3), 3};
  f.create_group("/render/members");
  f.set_attr("/render/members", "step", r.render_step);
  for (const StudySummaryMemberSurface& m : r.render_members) {
    const std::string g = "/render/members/" + m.name;
    f.write(g + "/positions", m.positions, {static_cast<hsize_t>(m.positions.size() / 3), 3});
    f.write(g + "/texture", m.texture, {static_cast<hsize_t>(m.texture.size())});
    f.write(g + "/triangles", r.triangles, tri_dims);
    f.set_attr(g, "a", m.a);
    f.set_attr(g, "b", m.b);
    f.set_attr("/render/members", "texture", r.render_texture);
  }
  for (auto [eig, g] :
       {std::pair{&r.eigen_smooth, "/render/eigen/smooth"}, {&r.eigen_folded, "/render/eigen/folded"}}) {
    if (!*eig) continue;
    write_eigen_group(f, g, **eig, &r.triangles);
  }
  f.set_attr("/", "member_run_hashes", hashes_json(r.member_run_hashes));
  f.set_attr("/", "member_analysis_hashes", hashes_json(r.member_analysis_hashes));
  if (!r.axes.empty()) {
    nlohmann::json keys = nlohmann::json::array(), names = nlohmann::json::array();
    for (const StudySummaryAxis& a : r.axes) keys.push_back(a.key);
    for (const std::string& n : r.member_names) names.push_back(n);
    f.create_group("/grid/axes");
    f.set_attr("/grid/axes", "keys", keys.dump());
    f.set_attr("/grid/axes", "combine", r.combine);
    f.set_attr("/grid/axes", "members", names.dump());
    for (size_t i = 0; i < r.axes.size(); ++i) {
      const std::string d = "/grid/axes/" + std::to_string(i);
      f.write(d, r.axes[i].values, {r.axes[i].values.size()});
      f.set_attr(d, "key", r.axes[i].key);
    }
    f.write("/grid/member_dt", r.member_dt, {nm});
    f.write("/grid/member_steps", r.member_steps, {nm, ns});
  }
}

StudySummaryRecord read_study_summary(const File& f) {
  StudySummaryRecord r;
  const std::string file = f.path().string();
  r.command_line = f.attr_string("/", "command_line");
  r.omp_threads = static_cast<int>(f.attr_int("/", "omp_threads"));
  const ConfigText c = read_config(f);
  r.config_toml = c.toml;
  r.config_json = c.json;
  r.study = f.attr_string("/", "study");
  r.dt = f.attr_double("/", "dt");
  r.reference_member = f.attr_int("/", "reference_member");
  if (f.exists("/grid/a")) r.grid_a = f.read_double("/grid/a");
  if (f.exists("/grid/b")) r.grid_b = f.read_double("/grid/b");
  r.steps = f.read_int64("/steps");
  const size_t ns = r.steps.size();
  if (f.exists("/grid/axes")) {
    const auto list = [&](const std::string& attr) {
      const std::string where = file + ": /grid/axes@" + attr;
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(f.attr_string("/grid/axes", attr));
      } catch (const nlohmann::json::exception& e) {
        throw DataError("h5-schema", where + " is not JSON (" + e.what() + ")");
      }
      if (!j.is_array()) throw DataError("h5-schema", where + " must be a JSON list");
      std::vector<std::string> out;
      for (const auto& v : j) {
        if (!v.is_string()) throw DataError("h5-schema", where + " must be a list of strings");
        out.push_back(v.get<std::string>());
      }
      return out;
    };
    const std::vector<std::string> keys = list("keys");
    r.combine = f.attr_string("/grid/axes", "combine");
    if (r.combine != "product" && r.combine != "zip")
      throw DataError("h5-schema", file + ": /grid/axes@combine is '" + r.combine + "', not product or zip");
    r.member_names = list("members");
    for (size_t i = 0; i < keys.size(); ++i) {
      const std::string d = "/grid/axes/" + std::to_string(i);
      StudySummaryAxis a{f.attr_string(d, "key"), f.read_double(d)};
      if (a.key != keys[i])
        throw DataError("h5-schema",
                        file + ": " + d + "@key is '" + a.key + "', /grid/axes@keys says '" + keys[i] + "'");
      r.axes.push_back(std::move(a));
    }
    if (r.axes.empty()) throw DataError("h5-schema", file + ": /grid/axes lists no axis");
  } else if (!f.exists("/grid/a") || !f.exists("/grid/b")) {
    throw DataError("h5-schema", file + ": neither /grid/axes nor /grid/a and /grid/b; is this a study summary?");
  }
  size_t cells = 1;
  for (hsize_t d : summary_grid_dims(r)) cells *= d;
  if (!r.axes.empty()) {
    const size_t nm = ns ? cells / ns : 0;
    r.member_dt = read_double_n(f, "/grid/member_dt", nm);
    r.member_steps = f.read_int64("/grid/member_steps");
    if (r.member_steps.size() != nm * ns || r.member_names.size() != nm)
      throw DataError("h5-schema", file + ": /grid/member_steps or /grid/axes@members is not one entry per member");
  }
  r.t = read_double_n(f, "/t", ns);
  r.frob = read_double_n(f, "/frob", cells);
  r.frob_A = read_double_n(f, "/frob_A", cells);
  r.norm_b = read_double_n(f, "/norm_b", cells);
  r.gi = read_double_n(f, "/gi", cells);
  if (f.exists("/wavelength")) {
    r.wavelength = read_double_n(f, "/wavelength", cells);
    r.wavelength_degree = read_double_n(f, "/wavelength_degree", cells);
  }
  // Textures in the order of the detail objects (the configuration's), as in the member files.
  const nlohmann::json members = [&] {
    try {
      return nlohmann::json::parse(f.read_string("/members_json"));
    } catch (const nlohmann::json::exception& e) {
      throw DataError("h5-schema", file + ": /members_json is not JSON (" + e.what() + ")");
    }
  }();
  if (!members.is_object()) throw DataError("h5-schema", file + ": /members_json must be a JSON object");
  for (const auto& [name, detail] : members.items())
    r.members.emplace_back(name, parse_study_member_detail(detail.dump(), file + ": /members_json " + name));
  std::vector<std::string> names = f.exists("/corr") ? f.list("/corr") : std::vector<std::string>{};
  if (!r.members.empty()) {
    std::vector<std::string> ordered;
    for (const StudyMemberDetail& d : r.members.front().second)
      if (std::find(ordered.begin(), ordered.end(), d.texture) == ordered.end()) ordered.push_back(d.texture);
    for (const std::string& n : names)
      if (std::find(ordered.begin(), ordered.end(), n) == ordered.end()) ordered.push_back(n);
    names = ordered;
  }
  for (const std::string& n : names) {
    StudySummaryTexture t;
    t.name = n;
    t.corr_plain = read_double_n(f, "/corr/" + n + "/plain", cells);
    t.corr_area = read_double_n(f, "/corr/" + n + "/area", cells);
    t.corr_reverse_plain = read_double_n(f, "/corr_reverse/" + n + "/plain", cells);
    t.corr_reverse_area = read_double_n(f, "/corr_reverse/" + n + "/area", cells);
    const std::string m = "/map/" + n;
    t.flipped_area_fraction = read_double_n(f, m + "/flipped_area_fraction", cells);
    t.degree = read_double_n(f, m + "/degree", cells);
    t.status = statuses_from_codes(f, "/status/" + n, read_int32_n(f, "/status/" + n, cells));
    t.selection = read_int32_n(f, "/selection/" + n, 3 * cells);
    r.textures.push_back(std::move(t));
  }
  r.render_step = f.attr_int("/render/members", "step");
  if (f.has_attr("/render/members", "texture")) r.render_texture = f.attr_string("/render/members", "texture");
  for (const std::string& n : f.list("/render/members")) {
    const std::string g = "/render/members/" + n;
    StudySummaryMemberSurface s;
    s.name = n;
    s.a = f.attr_double(g, "a");
    s.b = f.attr_double(g, "b");
    s.positions = f.read_double(g + "/positions");
    s.texture = f.read_double(g + "/texture");
    if (r.triangles.empty()) r.triangles = f.read_int32(g + "/triangles");
    r.render_members.push_back(std::move(s));
  }
  for (auto [eig, g] :
       {std::pair{&r.eigen_smooth, "/render/eigen/smooth"}, {&r.eigen_folded, "/render/eigen/folded"}}) {
    const std::string grp = g;
    if (!f.exists(grp)) continue;
    *eig = read_eigen_group(f, grp);
    if (r.triangles.empty()) r.triangles = f.read_int32(grp + "/triangles");
  }
  r.member_run_hashes = read_hashes(f, "member_run_hashes");
  r.member_analysis_hashes = read_hashes(f, "member_analysis_hashes");
  return r;
}

}  // namespace cf::h5
