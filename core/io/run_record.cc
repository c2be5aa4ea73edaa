#include "core/io/run_record.h"

#include <openssl/evp.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>

#include "core/error.h"
#include "core/io/output.h"
#include "core/time.h"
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

namespace {

// An output lock (".NAME.lock") or a file being written ("NAME.tmp.PID"): reckon's own bookkeeping beside an
// output that may lie in a deployment's folder, not a recording.
bool IsRunBookkeeping(const std::string& name) {
  if (name.size() > 6 && name[0] == '.' && name.compare(name.size() - 5, 5, ".lock") == 0) return true;
  const std::size_t at = name.rfind(".tmp.");
  return at != std::string::npos && at + 5 < name.size() &&
         name.find_first_not_of("0123456789", at + 5) == std::string::npos;
}

}  // namespace

std::vector<std::string> Sha256OfFiles(const std::vector<std::string>& paths) {
  std::vector<std::string> out;
  out.reserve(paths.size());
  for (const std::string& p : paths) out.push_back(Sha256OfFile(p));
  return out;
}

std::vector<std::string> FilesUnder(const std::string& path) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  if (fs::is_regular_file(path)) {
    files.push_back(path);
  } else if (fs::is_directory(path)) {
    for (const auto& entry : fs::recursive_directory_iterator(path)) {
      if (entry.is_regular_file() && !IsRunBookkeeping(entry.path().filename().string())) {
        files.push_back(entry.path().string());
      }
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::optional<nlohmann::json> ReadRunRecordJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  return nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
}

nlohmann::json ListOutputs(const std::string& folder, bool with_sha256) {
  namespace fs = std::filesystem;
  nlohmann::json outputs = nlohmann::json::array();
  for (const std::string& f : FilesUnder(folder)) {
    const std::string name = fs::path(f).lexically_relative(folder).generic_string();
    if (name == "run.json") continue;
    nlohmann::json entry = {{"file", name}};
    if (with_sha256) entry["sha256"] = Sha256OfFile(f);
    outputs.push_back(entry);
  }
  return outputs;
}

std::string RunRecordText(const RunRecord& record) {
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
      Seconds(record.start);
  nlohmann::json inputs = nlohmann::json::array();
  const bool hashed = record.input_sha256.size() == record.inputs.size();
  for (std::size_t i = 0; i < record.inputs.size(); ++i) {
    const std::string& input = record.inputs[i];
    inputs.push_back({{"path", input}, {"sha256", hashed ? record.input_sha256[i] : Sha256OfFile(input)}});
  }
  j["inputs"] = inputs;
  j["results"] = record.results;
  return j.dump(2) + "\n";
}

void WriteRunRecord(const RunRecord& record, const std::string& path) {
  WriteFileAtomically(path, RunRecordText(record));
}

}  // namespace reckon
