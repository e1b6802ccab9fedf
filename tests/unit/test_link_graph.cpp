// Each process links what it uses and nothing else, as the dynamic linker
// sees it (ldd): the agent carries no LibTorch and no ray tracer, the vision
// mapper no simulator, the simulator no LibTorch. A library that drags in
// another concern (the vision library linking the simulator, say) fails here.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace {

// The names of the shared libraries `binary` loads ("libtorch_cpu", ...).
std::vector<std::string> shared_libraries(const std::string& binary) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(("ldd " + binary + " 2>&1").c_str(), "r"), ::pclose);
  std::vector<std::string> names;
  if (!pipe) return names;
  std::array<char, 4096> line{};
  while (std::fgets(line.data(), line.size(), pipe.get())) {
    std::string l(line.data());
    const auto start = l.find_first_not_of(" \t");
    const auto dot = l.find(".so", start);
    if (start != std::string::npos && dot != std::string::npos) names.push_back(l.substr(start, dot - start));
  }
  return names;
}

struct Expectation {
  std::string process;
  std::vector<std::string> needs, never;
};

// `dir` empty: the processes are full paths.
void check(const std::string& dir, const std::vector<Expectation>& binaries) {
  for (const auto& p : binaries) {
    const auto libs = shared_libraries(dir.empty() ? p.process : dir + "/" + p.process);
    ASSERT_FALSE(libs.empty()) << "ldd read no library of " << p.process;
    const auto has = [&](const std::string& name) { return std::find(libs.begin(), libs.end(), name) != libs.end(); };
    for (const auto& n : p.needs) EXPECT_TRUE(has(n)) << p.process << " does not load " << n << ": is the check reading the right file?";
    for (const auto& n : p.never) EXPECT_FALSE(has(n)) << p.process << " loads " << n << ", which is not its concern";
  }
}

TEST(LinkGraph, EveryProcessLoadsOnlyTheLibrariesOfItsConcern) {
  const std::vector<Expectation> processes = {
      {"daf_agent", {"libfastrtps", "libompl"}, {"libtorch_cpu", "libc10", "libembree3", "libmysofa", "libfftw3"}},
      {"daf_vision_mapper", {"libfastrtps", "libtorch_cpu"}, {"libembree3", "libmysofa", "libfftw3", "libompl"}},
      // The features need no FFTW since their own lane transform (components/audio/src/lane_fft.hpp).
      {"daf_sound_perception", {"libfastrtps", "libtorch_cpu"}, {"libembree3", "libmysofa", "libompl", "libfftw3"}},
      {"daf_inversion", {"libfastrtps", "libtorch_cpu"}, {"libembree3", "libmysofa", "libompl"}},
      {"daf_sim_bridge", {"libfastrtps", "libembree3", "libmysofa"}, {"libtorch_cpu", "libc10", "libompl"}},
      {"daf_probe_sink", {"libfastrtps"}, {"libtorch_cpu", "libembree3", "libmysofa", "libompl", "libopencv_core"}},
  };
  check(DAF_BIN_DIR, processes);
}

// The Python package's extensions, one per concern: `import daf.sim` loads
// no LibTorch and no DDS, `import daf.dds` no simulator and no LibTorch.
TEST(LinkGraph, EveryPythonModuleLoadsOnlyTheLibrariesOfItsConcern) {
  const std::vector<std::string> heavy = {"libtorch_cpu", "libc10", "libfastrtps", "libembree3", "libmysofa", "libompl"};
  const auto but = [&](std::vector<std::string> allowed) {
    std::vector<std::string> never;
    for (const auto& h : heavy)
      if (std::find(allowed.begin(), allowed.end(), h) == allowed.end()) never.push_back(h);
    return never;
  };
  check("", {
      {DAF_PY_FEATURES, {}, [&] { auto never = but({}); never.push_back("libfftw3"); return never; }()},
      {DAF_PY_SIM, {"libembree3", "libmysofa"}, but({"libembree3", "libmysofa"})},
      {DAF_PY_MODEL, {"libtorch_cpu"}, but({"libtorch_cpu", "libc10"})},
      {DAF_PY_DDS, {"libfastrtps"}, but({"libfastrtps"})},
  });
}

}  // namespace
