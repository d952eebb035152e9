// perception/vae_plugin.h: libtorch is mapped only once the first VaeNet is made, and where the
// plugin is looked for. First in perception_vae_test's sources, so that even a whole-binary run
// starts with it (ctest runs every case in a fresh process).
#include "perception/vae_plugin.h"

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <fstream>
#include <sstream>

#include "perception/vae_net.h"

namespace lagr::perception {
namespace {

std::string Maps() {
  std::ifstream in("/proc/self/maps");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(VaePlugin, LibtorchIsMappedOnlyOnceAVaeNetIsMade) {
  const std::string before = Maps();
  ASSERT_FALSE(before.empty());
  EXPECT_EQ(before.find("libtorch"), std::string::npos) << "libtorch mapped before any VaeNet";
  EXPECT_EQ(before.find("liblagr_vae_torch"), std::string::npos);
  const VaeNet net(VaeConfig{}, 1);
  const std::string after = Maps();
  EXPECT_NE(after.find("liblagr_vae_torch"), std::string::npos);
  EXPECT_NE(after.find("libtorch_cpu"), std::string::npos);
  EXPECT_EQ(net.config().latent, 50);
  // The plugin's libraries joined the global scope (RTLD_GLOBAL), so vae_net.cc's lookup of
  // OpenBLAS's thread setter finds it as when the executables linked libtorch.
  if (after.find("libopenblas") != std::string::npos) {
    EXPECT_NE(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"), nullptr);
  }
}

TEST(VaePlugin, CandidatesAreTheEnvironmentsOrTheBuildTreeThenNextToTheExecutable) {
  ASSERT_EQ(setenv("LAGRSIM_VAE_PLUGIN", "/nowhere/plugin.so", 1), 0);
  EXPECT_EQ(VaePluginCandidates(), std::vector<std::string>{"/nowhere/plugin.so"});
  ASSERT_EQ(unsetenv("LAGRSIM_VAE_PLUGIN"), 0);
  const std::vector<std::string> c = VaePluginCandidates();
  ASSERT_EQ(c.size(), 3u);
  EXPECT_NE(c[0].find("perception/liblagr_vae_torch.so"), std::string::npos) << c[0];
  EXPECT_NE(c[1].find("tests/perception/liblagr_vae_torch.so"), std::string::npos) << c[1];
  EXPECT_NE(c[2].find("tests/lib/liblagr_vae_torch.so"), std::string::npos) << c[2];
}

}  // namespace
}  // namespace lagr::perception
