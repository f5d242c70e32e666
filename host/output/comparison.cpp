#include "host/output/comparison.hpp"

#include "host/output/schema.hpp"

namespace cf::h5 {

namespace {

constexpr const char* kA = "/A";
constexpr const char* kB = "/B";
constexpr const char* kCorr = "/correlation";

}  // namespace

void write_comparison(File& f, const ComparisonRecord& r) {
  write_provenance(f, r.command_line, static_cast<int>(r.omp_threads));
  write_surface_analysis(f, kA, r.a);
  write_surface_analysis(f, kB, r.b);
  f.create_group(kCorr);
  f.set_attr(kCorr, "plain_ab", r.plain_ab);
  f.set_attr(kCorr, "area_ab", r.area_ab);
  f.set_attr(kCorr, "plain_ba", r.plain_ba);
  f.set_attr(kCorr, "area_ba", r.area_ba);
  f.set_attr(kCorr, "texture", r.texture);
  f.set_attr(kCorr, "T", r.smooth_time);
  f.set_attr(kCorr, "status", r.status);
  if (r.a_on_b.size() > 0) {
    const std::string c = kCorr;
    f.write(c + "/a_on_b", to_std_vector(r.a_on_b), {static_cast<hsize_t>(r.a_on_b.size())});
    f.write(c + "/b_on_a", to_std_vector(r.b_on_a), {static_cast<hsize_t>(r.b_on_a.size())});
    f.set_attr(kCorr, "fallbacks_ab", r.fallbacks_ab);
    f.set_attr(kCorr, "fallbacks_ba", r.fallbacks_ba);
  }
  f.set_attr("/", "status", r.status);
}

ComparisonRecord read_comparison(const File& f) {
  ComparisonRecord r;
  const Provenance p = read_provenance(f);
  r.command_line = p.command_line;
  r.omp_threads = p.omp_threads;
  r.a = read_surface_analysis(f, kA);
  r.b = read_surface_analysis(f, kB);
  r.plain_ab = f.attr_double(kCorr, "plain_ab");
  r.area_ab = f.attr_double(kCorr, "area_ab");
  r.plain_ba = f.attr_double(kCorr, "plain_ba");
  r.area_ba = f.attr_double(kCorr, "area_ba");
  r.texture = f.attr_string(kCorr, "texture");
  r.smooth_time = f.attr_double(kCorr, "T");
  r.status = f.attr_string(kCorr, "status");
  const std::string c = kCorr;
  if (f.exists(c + "/a_on_b")) {
    r.a_on_b = read_vector(f, c + "/a_on_b");
    r.b_on_a = read_vector(f, c + "/b_on_a");
    r.fallbacks_ab = f.attr_int(kCorr, "fallbacks_ab");
    r.fallbacks_ba = f.attr_int(kCorr, "fallbacks_ba");
  }
  return r;
}

}  // namespace cf::h5
