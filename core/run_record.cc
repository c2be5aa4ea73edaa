#include "core/run_record.h"

#include <openssl/evp.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>

#include "core/error.h"
#include "core/output.h"
#include "core/version.h"

namespace reckon {

std::string Sha256OfFile(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) throw InputError(At(path, 0, "cannot open for checksumming; check that it exists and is readable"));
  std::unique_ptr<EVP_MD_CTX, void (*)(EVP_MD_CTX*)> ctx(EVP_MD_CTX_new(), &EVP_MD_CTX_free);
  EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr);
  std::array<unsigned char, 1 << 16> buffer;
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), file.get())) > 0) {
    EVP_DigestUpdate(ctx.get(), buffer.data(), n);
  }
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_DigestFinal_ex(ctx.get(), digest, &length);
  static const char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) {
    hex.push_back(kHex[digest[i] >> 4]);
    hex.push_back(kHex[digest[i] & 15]);
  }
  return hex;
}

std::vector<std::string> FilesUnder(const std::string& path) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  if (fs::is_regular_file(path)) {
    files.push_back(path);
  } else if (fs::is_directory(path)) {
    for (const auto& entry : fs::recursive_directory_iterator(path)) {
      if (entry.is_regular_file()) files.push_back(entry.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

void WriteRunRecord(const RunRecord& record, const std::string& path) {
  nlohmann::json j;
  j["reckon_version"] = kVersion;
  j["command"] = record.command;
  j["argv"] = record.argv;
  j["options"] = record.options;
  j["seed"] = record.seed;
  std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  j["finished_utc"] = stamp;
  j["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - record.start).count();
  nlohmann::json inputs = nlohmann::json::array();
  for (const std::string& input : record.inputs) {
    inputs.push_back({{"path", input}, {"sha256", Sha256OfFile(input)}});
  }
  j["inputs"] = inputs;
  j["results"] = record.results;
  WriteFileAtomically(path, j.dump(2) + "\n");
}

}  // namespace reckon
