#include "figures/pipeline/report_page.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <sstream>

#include "figures/pipeline/plan.hpp"

namespace granseg::figures {

std::string html_escaped(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

// The CSS class of an outcome word, which colours it (and names it for the browser test).
std::string outcome_class(const std::string& word) {
  std::string c = "outcome-";
  for (const char ch : word) c += ch == ' ' ? '-' : ch;
  return c;
}

std::string outcome_span(const std::string& word) {
  return "<span class=\"outcome " + outcome_class(word) + "\">" + html_escaped(word) + "</span>";
}

constexpr const char* kStyle = R"(
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; margin: 2em auto; max-width: 72em;
       color: #222; line-height: 1.4; padding: 0 1em; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; } h2 { margin-top: 2em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.6em 0; width: 100%; }
th, td { border: 1px solid #ddd; padding: 0.3em 0.5em; text-align: left; vertical-align: top; font-size: 0.92em; }
th { background: #f3f3f3; }
.outcome { font-weight: bold; padding: 0 0.3em; border-radius: 0.2em; }
.outcome-reproduced, .outcome-holds { color: #fff; background: #1b7837; }
.outcome-not-reproduced, .outcome-fails { color: #fff; background: #b2182b; }
.outcome-not-resolved, .outcome-unresolved, .outcome-no-data { color: #222; background: #fdb863; }
.differs { color: #b2182b; font-weight: bold; }
figure { margin: 0.8em 0; } figure img { max-width: 100%; border: 1px solid #eee; }
img[data-loaded="no"] { min-height: 3em; outline: 3px dashed #b2182b; }
.meta { color: #555; font-size: 0.92em; }
)";

// Marks each image loaded or not (data-loaded), so that a reader and the browser test see a
// broken link at once.
constexpr const char* kImageCheck = R"(
for (const img of document.images) {
  const mark = () => img.setAttribute('data-loaded', img.complete && img.naturalWidth > 0 ? 'yes' : 'no');
  if (img.complete) mark(); else { img.addEventListener('load', mark); img.addEventListener('error', mark); }
}
)";

void summary_table(std::ostringstream& h, const ReportPage& page) {
  h << "<table><tr><th>figure</th><th>outcome</th><th>committed expectation</th><th>drift</th>"
    << "<th>runs</th><th>cost</th></tr>\n";
  for (const PageFigure& f : page.figures) {
    h << "<tr><td><a href=\"#" << f.id << "\">" << html_escaped(f.id) << "</a>: " << html_escaped(f.title)
      << "</td><td>" << outcome_span(figure_outcome_name(f.verdict.outcome)) << "</td><td"
      << (f.expectation == "as expected" ? "" : " class=\"differs\"") << ">" << html_escaped(f.expectation)
      << "</td><td>" << html_escaped(f.drift.empty() ? "not compared" : f.drift.substr(0, f.drift.find(':')))
      << "</td><td>" << f.runs << "</td><td>" << core_time_text(f.estimated_core_s) << " estimated"
      << (f.measured_runs > 0
              ? "; " + core_time_text(f.measured_core_s) + " measured (" + std::to_string(f.measured_runs) + " runs)"
              : "")
      << "</td></tr>\n";
  }
  h << "</table>\n";
}

void figure_section(std::ostringstream& h, const PageFigure& f) {
  const Verdict& v = f.verdict;
  h << "<section id=\"" << f.id << "\"><h2>" << html_escaped(f.id) << ": " << html_escaped(f.title) << " &mdash; "
    << outcome_span(figure_outcome_name(v.outcome)) << "</h2>\n";
  h << "<p><b>The paper:</b> " << html_escaped(v.claim.claim) << "</p>\n";
  if (!f.plot.empty())
    h << "<figure><img src=\"" << html_escaped(f.plot) << "\" alt=\"" << html_escaped(f.id) << " at this profile\">"
      << "</figure>\n";
  h << "<p class=\"meta\">";
  for (std::size_t i = 0; i < f.links.size(); ++i)
    h << (i ? " &middot; " : "") << "<a href=\"" << html_escaped(f.links[i].second) << "\">"
      << html_escaped(f.links[i].first) << "</a>";
  h << "</p>\n";
  if (!v.claim.readable) h << "<p>" << html_escaped(v.claim.measured) << "</p>\n";
  h << "<table><tr><th>condition</th><th>reading</th><th>on the data</th>";
  for (const ControlVerdict& c : v.controls) h << "<th>control " << html_escaped(c.name) << "</th>";
  h << "</tr>\n";
  for (const ConditionResult& c : v.claim.conditions) {
    h << "<tr><td>" << html_escaped(c.id) << "</td><td>" << html_escaped(c.reading) << "</td><td>"
      << outcome_span(outcome_name(v.of(c))) << " " << html_escaped(c.measured) << "</td>";
    for (const ControlVerdict& k : v.controls) {
      const ConditionResult* on_control = k.claim.condition(c.id);
      const bool carries = std::find(k.mechanism.begin(), k.mechanism.end(), c.id) != k.mechanism.end();
      h << "<td>"
        << (on_control ? outcome_span(outcome_name(on_control->outcome)) + " " + html_escaped(on_control->measured)
                       : std::string("&ndash;"))
        << (carries ? " <i>(must fail)</i>" : "") << "</td>";
    }
    h << "</tr>\n";
  }
  std::string expectation = f.expectation;
  if (!expectation.empty())
    expectation[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(expectation[0])));
  h << "</table>\n<p class=\"meta\">Outcome: " << html_escaped(v.why()) << ". " << html_escaped(expectation) << ".";
  if (!f.drift.empty()) h << " Drift: " << html_escaped(f.drift) << ".";
  h << "</p></section>\n";
}

}  // namespace

void write_report_page(const std::string& path, const ReportPage& page) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>granseg figures, profile "
    << html_escaped(page.profile) << "</title>\n<style>" << kStyle << "</style></head>\n<body>\n";
  h << "<h1>granseg: the figures of Ehrhardt, Stephenson &amp; Reis, Phys. Rev. E 71, 041301 (2005)</h1>\n";
  h << "<p class=\"meta\">Profile <b>" << html_escaped(page.profile)
    << "</b>: " << html_escaped(page.profile_description) << "<br>granseg " << html_escaped(page.version) << ", commit "
    << html_escaped(page.commit)
    << ". Each outcome is computed from the figure's data and its controls' (the figure rerun with the paper's "
       "mechanism removed): <i>reproduced</i> where every condition holds and every control fails one carrying "
       "its mechanism, <i>not reproduced</i> where a condition fails, <i>not resolved</i> otherwise "
       "(docs/figures.md).</p>\n";
  summary_table(h, page);
  for (const PageFigure& f : page.figures) figure_section(h, f);
  h << "<script>" << kImageCheck << "</script>\n</body></html>\n";
  write_atomically(path, h.str());
}

}  // namespace granseg::figures
