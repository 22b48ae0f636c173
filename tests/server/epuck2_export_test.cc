// Tests for server/export/epuck2_export.cc as text, and `swarmmap export` (the module itself is
// built and run by tests/export).
#include "export/epuck2_export.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "cli_helpers.h"

namespace swarm::exporter {
namespace {

using swarm::testing::cli::swarmmap;
using swarm::testing::cli::temp_dir;

TEST(Epuck2Export, ProvenanceCannotCloseTheComment) {
  auto g = config::load_builtin_genome("report");
  ASSERT_TRUE(g.ok());
  g.value.provenance = {{"note", "ends here */ int injected; /* and \x01 a control byte"}};
  const Epuck2Module clean = export_epuck2(config::load_builtin_genome("report").value, "report");
  const Epuck2Module m = export_epuck2(g.value, "x */ y");
  // the comment markers are the generator's own, as many as in a clean export
  auto count = [](const std::string& text, const char* what) {
    int n = 0;
    for (size_t k = text.find(what); k != std::string::npos; k = text.find(what, k + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count(m.header, "*/"), count(clean.header, "*/"));
  EXPECT_EQ(count(m.header, "/*"), count(clean.header, "/*"));
  EXPECT_NE(m.header.find("ends here * / int injected; / * and"), std::string::npos);
  EXPECT_NE(m.header.find("x * / y"), std::string::npos);
  EXPECT_EQ(m.header.find('\x01'), std::string::npos);
}

TEST(Epuck2Export, TheWeightsAreTheGenomesAsFloat32) {
  auto g = config::load_builtin_genome("report");
  ASSERT_TRUE(g.ok());
  const Epuck2Module m = export_epuck2(g.value, "report");
  const std::vector<double> w = weights_from_genes(g.value.job.network, g.value.genes);
  ASSERT_EQ(w.size(), 43u);
  char first[40];
  std::snprintf(first, sizeof first, " %.9gf,", static_cast<double>(static_cast<float>(w[0])));
  EXPECT_NE(m.source.find(first), std::string::npos) << first;
  EXPECT_NE(m.header.find("#define SMC_NUM_WEIGHTS 43"), std::string::npos);
  EXPECT_NE(m.header.find("#define SMC_NUM_RAB_INPUTS 0"), std::string::npos);
  EXPECT_EQ(m.source.find("malloc"), std::string::npos);
}

TEST(Epuck2Export, TheCommandWritesTheFourFilesAndRefusesBadArguments) {
  const std::string out = temp_dir("export_epuck2");
  const auto ok = swarmmap("export explore_map --target epuck2 --out " + out);
  ASSERT_EQ(ok.code, 0) << ok.output;
  for (const char* f : {kHeaderFile, kSourceFile, kExampleFile, kReadmeFile})
    EXPECT_TRUE(std::filesystem::is_regular_file(out + "/" + f)) << f;
  const auto target = swarmmap("export explore_map --target epuck1 --out " + out);
  EXPECT_EQ(target.code, 2);
  EXPECT_NE(target.output.find("--target"), std::string::npos) << target.output;
  EXPECT_EQ(swarmmap("export /no/genome.json --target epuck2 --out " + out).code, 2);
  EXPECT_EQ(swarmmap("export explore_map --out " + out).code, 2);
  // a genome trained under the layer exports with it; --connectivity gives another (or none)
  const auto tether = swarmmap("export explore_tether --target epuck2 --out " + out + "/t");
  ASSERT_EQ(tether.code, 0) << tether.output;
  std::ifstream header(out + "/t/" + kHeaderFile);
  const std::string text((std::istreambuf_iterator<char>(header)), {});
  EXPECT_NE(text.find("#define SMC_LAYER 1"), std::string::npos);
  EXPECT_NE(text.find("#define SMC_LAYER_TETHER 1"), std::string::npos);
  const auto k =
      swarmmap("export explore_map --target epuck2 --connectivity k_nearest --out " + out + "/k");
  ASSERT_EQ(k.code, 0) << k.output;
  std::ifstream kheader(out + "/k/" + kHeaderFile);
  const std::string ktext((std::istreambuf_iterator<char>(kheader)), {});
  EXPECT_NE(ktext.find("#define SMC_LAYER_TETHER 0"), std::string::npos);
  EXPECT_NE(ktext.find("connectivity_at_export: k_nearest (given to swarmmap export; trained "
                       "with none)"),
            std::string::npos);
  const auto bad =
      swarmmap("export explore_map --target epuck2 --connectivity sideways --out " + out + "/b");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--connectivity"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace swarm::exporter
