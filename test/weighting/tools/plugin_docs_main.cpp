// swicp_plugin_docs --check|--write <docs/config.md>: keeps the plugin tables in docs/config.md equal
// to what the built plugins publish (test_weighting's DocsMatchCode runs the same check).
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "../docs_plugins.hpp"

int main(int argc, char** argv) {
  if (argc != 3 || (std::string(argv[1]) != "--check" && std::string(argv[1]) != "--write")) {
    std::cerr << "usage: swicp_plugin_docs --check|--write <docs/config.md>\n";
    return 2;
  }
  try {
    std::ifstream in(argv[2]);
    if (!in) throw swicp::Error(std::string(argv[2]) + ": cannot read");
    std::stringstream text;
    text << in.rdbuf();
    const std::string generated = swicp::test::renderBuiltinPluginDocs();
    if (std::string(argv[1]) == "--check") {
      if (swicp::generatedSection(text.str()) == generated) return 0;
      std::cerr << argv[2] << ": plugin tables are out of date; run swicp_plugin_docs --write " << argv[2] << "\n";
      return 1;
    }
    const std::string updated = swicp::replaceGeneratedSection(text.str(), generated);
    std::ofstream(argv[2]) << updated;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
}
