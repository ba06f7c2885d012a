#include "swicp/weighting/plugin_docs.hpp"

#include <sstream>

#include "swicp/core/error.hpp"

namespace swicp {

namespace {

/// '|' separates table cells in Markdown; ranges like "huber|cauchy" need it escaped.
std::string cell(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '|')
      out += "\\|";
    else
      out += c;
  }
  return out.empty() ? "—" : out;
}

}  // namespace

std::string renderPluginDocs(const std::vector<std::shared_ptr<const PluginLibrary>>& plugins) {
  std::ostringstream md;
  for (const auto& plugin : plugins) {
    const swicp_weight_plugin_descriptor& d = plugin->descriptor();
    md << "\n### `" << d.name << "` (plugin version " << d.version << ")\n\n";
    if (d.param_count == 0) {
      md << "No parameters.\n";
      continue;
    }
    md << "| key | default | range | meaning |\n|---|---|---|---|\n";
    for (std::size_t i = 0; i < d.param_count; ++i) {
      const swicp_param_doc& p = d.params[i];
      md << "| `" << p.key << "` | " << cell(p.default_value) << " | " << cell(p.range) << " | " << cell(p.doc)
         << " |\n";
    }
  }
  md << '\n';
  return md.str();
}

std::string generatedSection(const std::string& markdown) {
  const std::size_t begin = markdown.find(kPluginDocsBegin);
  const std::size_t end = markdown.find(kPluginDocsEnd);
  if (begin == std::string::npos || end == std::string::npos || end < begin) return {};
  const std::size_t start = begin + kPluginDocsBegin.size();
  return markdown.substr(start, end - start);
}

std::string replaceGeneratedSection(const std::string& markdown, const std::string& section) {
  const std::size_t begin = markdown.find(kPluginDocsBegin);
  const std::size_t end = markdown.find(kPluginDocsEnd);
  if (begin == std::string::npos || end == std::string::npos || end < begin) {
    throw Error("docs/config.md: generated-section markers missing");
  }
  const std::size_t start = begin + kPluginDocsBegin.size();
  return markdown.substr(0, start) + section + markdown.substr(end);
}

}  // namespace swicp
