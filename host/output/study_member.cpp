#include "host/output/study_member.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "host/core/error.hpp"
#include "host/output/schema.hpp"

namespace cf::h5 {

std::string_view status_name(ComparisonStatus s) {
  for (const auto& i : kComparisonStatuses)
    if (i.status == s) return i.name;
  return "OTHER";
}

ComparisonStatus status_from_name(std::string_view name) {
  for (const auto& i : kComparisonStatuses)
    if (i.name == name) return i.status;
  return ComparisonStatus::Other;
}

std::string status_codes_legend() {
  std::string s;
  for (const auto& i : kComparisonStatuses) {
    if (!s.empty()) s += ' ';
    s += std::to_string(static_cast<int>(i.status)) + "=" + std::string(i.name);
  }
  return s;
}

std::vector<std::int32_t> status_codes(const std::vector<ComparisonStatus>& s) {
  std::vector<std::int32_t> c;
  c.reserve(s.size());
  for (ComparisonStatus x : s) c.push_back(static_cast<std::int32_t>(x));
  return c;
}

std::vector<ComparisonStatus> statuses_from_codes(const File& f, const std::string& path,
                                                  const std::vector<std::int32_t>& codes) {
  std::vector<ComparisonStatus> s;
  s.reserve(codes.size());
  for (std::int32_t c : codes) {
    if (c < 0 || c >= static_cast<std::int32_t>(kComparisonStatuses.size()))
      throw DataError("h5-schema", f.path().string() + ": " + path + " holds " + std::to_string(c) +
                                       ", not a status code (" + status_codes_legend() + ")");
    s.push_back(static_cast<ComparisonStatus>(c));
  }
  return s;
}

std::string study_member_detail_json(const std::vector<StudyMemberDetail>& d) {
  nlohmann::json j = nlohmann::json::array();
  for (const StudyMemberDetail& e : d)
    j.push_back({{"step", e.step},
                 {"texture", e.texture},
                 {"status", e.status},
                 {"selection_member", e.selection_member},
                 {"selection_reference", e.selection_reference},
                 {"flipped_member", e.flipped_member},
                 {"degree_member", e.degree_member},
                 {"smooth_time", e.smooth_time}});
  return j.dump();
}

std::vector<StudyMemberDetail> parse_study_member_detail(const std::string& json, const std::string& where) {
  std::vector<StudyMemberDetail> out;
  try {
    const nlohmann::json j = nlohmann::json::parse(json);
    if (!j.is_array()) throw DataError("h5-schema", where + ": expected a JSON array");
    // JSON has no NaN: nlohmann writes it as null.
    auto num = [](const nlohmann::json& v) { return v.is_null() ? NAN : v.get<double>(); };
    for (const auto& e : j) {
      StudyMemberDetail d;
      d.step = e.at("step").get<std::int64_t>();
      d.texture = e.at("texture").get<std::string>();
      d.status = e.at("status").get<std::string>();
      d.selection_member = e.at("selection_member").get<std::array<int, 3>>();
      d.selection_reference = e.at("selection_reference").get<std::array<int, 3>>();
      d.flipped_member = e.at("flipped_member").get<std::int64_t>();
      d.degree_member = num(e.at("degree_member"));
      d.smooth_time = num(e.at("smooth_time"));
      out.push_back(std::move(d));
    }
  } catch (const nlohmann::json::exception& e) {
    throw DataError("h5-schema", where + ": malformed detail JSON (" + e.what() + ")");
  }
  return out;
}

void write_eigen_group(File& f, const std::string& grp, const StudyMemberEigen& e,
                       const std::vector<std::int32_t>* triangles) {
  const auto nv = static_cast<hsize_t>(e.positions.size() / 3);
  f.write(grp + "/eigenvectors", e.eigenvectors, {6, nv});
  f.write(grp + "/positions", e.positions, {nv, 3});
  if (triangles) f.write(grp + "/triangles", *triangles, {static_cast<hsize_t>(triangles->size() / 3), 3});
  f.write(grp + "/selected", std::vector<std::int32_t>(e.selected.begin(), e.selected.end()), {3});
  f.set_attr(grp, "step", e.step);
}

StudyMemberEigen read_eigen_group(const File& f, const std::string& grp) {
  StudyMemberEigen e;
  e.eigenvectors = f.read_double(grp + "/eigenvectors");
  e.positions = f.read_double(grp + "/positions");
  const auto sel = f.read_int32(grp + "/selected");
  if (sel.size() != 3) throw DataError("h5-schema", f.path().string() + ": " + grp + "/selected must hold 3 indices");
  std::copy(sel.begin(), sel.end(), e.selected.begin());
  e.step = f.attr_int(grp, "step");
  return e;
}

namespace {

void write_vec(File& f, const std::string& path, const std::vector<double>& v) {
  f.write(path, v, {static_cast<hsize_t>(v.size())});
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("write_study_member: " + what);
}

constexpr const char* kOnePerStep = " (one per step)";

}  // namespace

void write_study_member(File& f, const StudyMemberRecord& r) {
  const size_t ns = r.steps.size();
  for (const auto* v : {&r.frob, &r.frob_A, &r.norm_b, &r.gi})
    require(v->size() == ns, "a drift array is not one per step");
  require(r.wavelength.size() == r.wavelength_degree.size() && (r.wavelength.empty() || r.wavelength.size() == ns),
          "the wavelength arrays are not one per step (or both empty)");
  for (const StudyMemberTexture& t : r.textures) {
    for (const auto* v : {&t.corr, &t.corr_area, &t.corr_rev, &t.corr_rev_area, &t.flipped_area_fraction, &t.degree})
      require(v->size() == ns, t.name + ": an array is not one per step");
    require(t.status.size() == ns && t.selection.size() == 3 * ns, t.name + ": status/selection sizes");
  }
  require(!r.render || r.render->positions.size() % 3 == 0, "render positions are not nv x 3");

  // The figure data first, in the order of the snapshot it comes from (the member's surface is
  // at the last step; at equal steps it comes before the eigenfunctions).
  struct Item {
    std::int64_t step;
    int order;
    std::function<void()> write;
  };
  std::vector<Item> items;
  if (r.render) {
    const StudyMemberSurface& s = *r.render;
    items.push_back({ns ? r.steps.back() : 0, 0, [&f, &s] {
                       f.write("/render/positions", s.positions, {static_cast<hsize_t>(s.positions.size() / 3), 3});
                       write_vec(f, "/render/texture", s.texture);
                       f.set_attr("/render", "texture", s.texture_name);
                     }});
  }
  for (auto [eig, g] :
       {std::pair{&r.eigen_smooth, "/render/eigen/smooth"}, {&r.eigen_folded, "/render/eigen/folded"}}) {
    if (!*eig) continue;
    const StudyMemberEigen& e = **eig;
    const std::string grp = g;
    require(e.eigenvectors.size() % 6 == 0 && e.positions.size() * 2 == e.eigenvectors.size(),
            grp + ": eigenvectors must be 6 x nv and positions nv x 3");
    items.push_back({e.step, 1, [&f, &e, grp] { write_eigen_group(f, grp, e); }});
  }
  std::stable_sort(items.begin(), items.end(),
                   [](const Item& x, const Item& y) { return x.step != y.step ? x.step < y.step : x.order < y.order; });
  for (const Item& i : items) i.write();

  f.write("/steps", r.steps, {static_cast<hsize_t>(ns)});
  write_vec(f, "/frob", r.frob);
  write_vec(f, "/frob_A", r.frob_A);
  write_vec(f, "/norm_b", r.norm_b);
  write_vec(f, "/gi", r.gi);
  if (!r.wavelength.empty()) {
    write_vec(f, "/wavelength", r.wavelength);
    write_vec(f, "/wavelength_degree", r.wavelength_degree);
  }
  for (const StudyMemberTexture& t : r.textures) {
    const std::string g = "/" + t.name;
    write_vec(f, g + "/corr", t.corr);
    write_vec(f, g + "/corr_area", t.corr_area);
    write_vec(f, g + "/corr_rev", t.corr_rev);
    write_vec(f, g + "/corr_rev_area", t.corr_rev_area);
    f.write(g + "/status", status_codes(t.status), {static_cast<hsize_t>(ns)});
    f.write(g + "/selection", t.selection, {static_cast<hsize_t>(ns), 3});
    write_vec(f, g + "/flipped_area_fraction", t.flipped_area_fraction);
    write_vec(f, g + "/degree", t.degree);
  }
  f.write_string("/detail_json", study_member_detail_json(r.detail));
  f.set_attr("/", "a", r.a);
  f.set_attr("/", "b", r.b);
  if (r.identity) {
    f.set_attr("/", "run_hash", r.identity->analysis_hash);
    f.set_attr("/", "member_run_hash", r.identity->member_run_hash);
    f.set_attr("/", "reference_run_hash", r.identity->reference_run_hash);
  }
}

StudyMemberRecord read_study_member(const File& f) {
  StudyMemberRecord r;
  const std::string file = f.path().string();
  r.a = f.attr_double("/", "a");
  r.b = f.attr_double("/", "b");
  r.steps = f.read_int64("/steps");
  const size_t ns = r.steps.size();
  r.frob = read_double_n(f, "/frob", ns, kOnePerStep);
  r.frob_A = read_double_n(f, "/frob_A", ns, kOnePerStep);
  r.norm_b = read_double_n(f, "/norm_b", ns, kOnePerStep);
  r.gi = read_double_n(f, "/gi", ns, kOnePerStep);
  if (f.exists("/wavelength")) {
    r.wavelength = read_double_n(f, "/wavelength", ns, kOnePerStep);
    r.wavelength_degree = read_double_n(f, "/wavelength_degree", ns, kOnePerStep);
  }
  // Texture groups are the root's children other than the fixed names.
  for (const std::string& n : f.list("/")) {
    if (n == "render" || n == "steps" || n == "frob" || n == "frob_A" || n == "norm_b" || n == "gi" ||
        n == "wavelength" || n == "wavelength_degree" || n == "detail_json")
      continue;
    StudyMemberTexture t;
    t.name = n;
    const std::string g = "/" + n;
    t.corr = read_double_n(f, g + "/corr", ns, kOnePerStep);
    t.corr_area = read_double_n(f, g + "/corr_area", ns, kOnePerStep);
    t.corr_rev = read_double_n(f, g + "/corr_rev", ns, kOnePerStep);
    t.corr_rev_area = read_double_n(f, g + "/corr_rev_area", ns, kOnePerStep);
    t.flipped_area_fraction = read_double_n(f, g + "/flipped_area_fraction", ns, kOnePerStep);
    t.degree = read_double_n(f, g + "/degree", ns, kOnePerStep);
    const auto codes = f.read_int32(g + "/status");
    t.selection = f.read_int32(g + "/selection");
    if (codes.size() != ns || t.selection.size() != 3 * ns)
      throw DataError("h5-schema", file + ": " + g + "/status or /selection does not have one entry per step");
    t.status = statuses_from_codes(f, g + "/status", codes);
    r.textures.push_back(std::move(t));
  }
  r.detail = parse_study_member_detail(f.read_string("/detail_json"), file + ": /detail_json");
  // The configuration's texture order is the order of the detail objects of a step.
  auto rank = [&](const StudyMemberTexture& t) {
    const auto it = std::find_if(r.detail.begin(), r.detail.end(), [&](const auto& d) { return d.texture == t.name; });
    return it - r.detail.begin();
  };
  std::stable_sort(r.textures.begin(), r.textures.end(),
                   [&](const auto& x, const auto& y) { return rank(x) < rank(y); });
  if (f.exists("/render/positions")) {
    StudyMemberSurface s;
    s.positions = f.read_double("/render/positions");
    s.texture = f.read_double("/render/texture");
    s.texture_name = f.attr_string("/render", "texture");
    r.render = std::move(s);
  }
  for (auto [eig, g] :
       {std::pair{&r.eigen_smooth, "/render/eigen/smooth"}, {&r.eigen_folded, "/render/eigen/folded"}}) {
    const std::string grp = g;
    if (!f.exists(grp)) continue;
    *eig = read_eigen_group(f, grp);
  }
  if (f.has_attr("/", "run_hash"))
    r.identity = StudyMemberIdentity{f.attr_string("/", "run_hash"), f.attr_string("/", "member_run_hash"),
                                     f.attr_string("/", "reference_run_hash")};
  return r;
}

}  // namespace cf::h5
