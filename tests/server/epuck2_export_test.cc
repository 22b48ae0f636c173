// Tests for server/export/epuck2_export.cc as text, and `swarmmap export` (the module itself is
// built and run by tests/export).
#include "export/epuck2_export.h"

#include <gtest/gtest.h>

#include <fstream>

#include <filesystem>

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
  // a genome evolved under the connectivity layer: refused, since the module has no layer yet
  nlohmann::json tethered = config::genome_to_json(config::load_genome("explore_map").value);
  tethered["job"]["controller"]["connectivity"] = "tether";
  tethered.erase("spec_hash");
  const std::string file = out + "/tethered.json";
  std::ofstream(file) << tethered.dump();
  const auto layer = swarmmap("export " + file + " --target epuck2 --out " + out + "/t");
  EXPECT_EQ(layer.code, 2) << layer.output;
  EXPECT_NE(layer.output.find("connectivity layer"), std::string::npos) << layer.output;
}

}  // namespace
}  // namespace swarm::exporter
