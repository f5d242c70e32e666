#pragma once
// The analysis side of a study (seed paper section II.C): per member and snapshot step the
// surface mapped back by M_ab^-1, the affine fit against the reference member (1, 1) and
// ||M(t) - M(0)||_F, and per texture the spectral comparison with the reference
// (host/analysis/compare.hpp), cached in <out>/members/<name>.analysis.h5
// (host/output/study_member.hpp); then the summary <out>/summary.h5
// (host/output/study_summary.hpp) gathered from those files.
#include <filesystem>
#include <vector>

#include "host/analysis/compare.hpp"
#include "host/output/study_member.hpp"
#include "host/output/study_summary.hpp"
#include "host/study/simulate_members.hpp"

namespace cf {

/// The status of one comparison, from the structured result: the first surface status that is
/// not OK (A before B), else OK when both correlations are, else the correlation's status.
h5::ComparisonStatus comparison_status(const analysis::CompareResult& r);

/// Whether member m's surfaces are kept for the figures: the corners and the centre of the grid
/// (a and b each the smallest, 1 or the largest), when [analysis] render is on.
bool render_member(const StudyConfig& cfg, const Member& m);

/// Member m's comparison with the reference `ref` at every snapshot step (reads both member
/// results). `render`: keep m's last surface; `reference_render`: keep the reference's
/// eigenfunctions at the first snapshot after 0 and at the last.
h5::StudyMemberRecord analyse_member(const StudyConfig& cfg, const StudyPrepared& p, const Member& m, const Member& ref,
                                     bool render, bool reference_render);

/// analyse_member written atomically to <out>/members/<name>.analysis.h5, unless that file is
/// already complete. A DataError names the member.
void analyse_member_cached(const StudyConfig& cfg, const StudyPrepared& p, const Member& m, const Member& ref);

/// The summary from every member's analysis file (each must be complete), with the run hashes
/// of the member files it is built from (host/study/member_identity.hpp).
h5::StudySummaryRecord gather_summary(const StudyConfig& cfg, const StudyPrepared& p,
                                      const std::vector<Member>& members, const Member& ref);

/// The summary written atomically to `path`; returns it.
std::filesystem::path write_summary(const std::filesystem::path& path, const h5::StudySummaryRecord& rec);

/// Comparisons without a correlation are statuses of the summary, not errors; but a study in
/// which not one comparison gave a correlation (not even the reference with itself) has no
/// result: DataError naming the summary and the first failure. Some failed: a warning with the
/// counts per status.
void report_failed_comparisons(const h5::StudySummaryRecord& s, const std::filesystem::path& summary);

}  // namespace cf
