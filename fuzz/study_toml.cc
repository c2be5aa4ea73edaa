// LoadStudy on an arbitrary manifest, in a folder with one deployment a manifest may name. Refusals are
// InputErrors; anything else is a bug.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/error.h"
#include "core/io/study.h"
#include "fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string dir = [] {
    const std::string d = reckon::fuzz::ScratchFolder() + "/study";
    std::filesystem::create_directories(d + "/d1");
    reckon::fuzz::WriteInPlace(d + "/d1/deployment.toml", "id = \"d1\"\n");
    return d;
  }();
  const std::string path = dir + "/study.toml";
  reckon::fuzz::WriteAndRead(path, data, size, [](const std::string& p) { reckon::LoadStudy(p); });
  return 0;
}
