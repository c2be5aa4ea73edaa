// netCDF-4 writing (chunked, shuffled, deflated; atomic by rename) and reading of one-dimensional tables.
#include "core/io/netcdf_io.h"

#include <netcdf.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <utility>
#include <mutex>

#include "core/error.h"
#include "core/io/input_file.h"
#include "core/io/output_folder.h"
#include "core/io/ranges.h"

namespace reckon {
namespace {

// netCDF-C (and the HDF5 beneath it, as Debian builds it) is not thread-safe: `batch` writes tracks from several
// workers, so every use of the library, from open to close, holds this lock.
std::recursive_mutex& LibraryLock() {
  static std::recursive_mutex lock;
  return lock;
}

// Throws InputError for a failed netCDF call, naming the file and what was being done.
void Check(int status, const std::string& path, const std::string& doing) {
  if (status == NC_NOERR) return;
  throw InputError(At(path, 0, doing + " failed: " + nc_strerror(status) +
                                   "; check the path, free disk space and that it is a netCDF-4 file"));
}

// The file while it is written: closed and removed unless Commit() renamed it onto its final name.
class TempNetcdf {
 public:
  explicit TempNetcdf(std::string path)
      : path_(std::move(path)), temp_(path_ + ".tmp." + std::to_string(static_cast<long>(::getpid()))) {
    CheckOutputFilePath(path_);  // As AtomicFile: not a special file, not an input of this run.
    const int status = nc_create(temp_.c_str(), NC_NETCDF4 | NC_CLOBBER, &ncid_);
    if (status != NC_NOERR) {
      throw InputError(At(path_, 0, std::string("cannot create output file (") + nc_strerror(status) +
                                        "); check that the directory exists and is writable"));
    }
  }
  ~TempNetcdf() {
    if (ncid_ >= 0) nc_close(ncid_);
    if (!committed_) std::remove(temp_.c_str());
  }
  TempNetcdf(const TempNetcdf&) = delete;
  TempNetcdf& operator=(const TempNetcdf&) = delete;

  int id() const { return ncid_; }
  void Commit() {
    const int ncid = ncid_;
    ncid_ = -1;
    Check(nc_close(ncid), path_, "closing the netCDF file");
    if (std::rename(temp_.c_str(), path_.c_str()) != 0) {
      throw InputError(At(path_, 0, "cannot rename " + temp_ + " onto it; check permissions of the directory"));
    }
    committed_ = true;
  }

 private:
  std::string path_, temp_;
  int ncid_ = -1;
  bool committed_ = false;
};

void PutText(int ncid, int varid, const std::string& name, const std::string& value, const std::string& path) {
  Check(nc_put_att_text(ncid, varid, name.c_str(), value.size(), value.data()), path, "writing attribute " + name);
}

// Defines the columns (and the trajectory name); returns their variable ids.
std::vector<int> DefineColumns(int ncid, int dim, const NetcdfTable& table, const NetcdfWriteOptions& o,
                               const std::string& path) {
  const std::size_t chunk = std::max<std::size_t>(1, std::min(table.rows, o.chunk_rows));
  std::vector<int> ids;
  for (const NetcdfColumn& c : table.columns) {
    int var = -1;
    Check(nc_def_var(ncid, c.name.c_str(), c.is_flag ? NC_BYTE : NC_DOUBLE, 1, &dim, &var), path,
          "defining variable " + c.name);
    Check(nc_def_var_chunking(ncid, var, NC_CHUNKED, &chunk), path, "chunking " + c.name);
    // Rows are written a chunk at a time, so a cache of one chunk does; netCDF's default (4 MiB per variable) would
    // be 28 MB for a track.
    Check(nc_set_var_chunk_cache(ncid, var, chunk * sizeof(double) + 4096, 7, 0.75f), path, "caching " + c.name);
    Check(nc_def_var_deflate(ncid, var, /*shuffle=*/1, /*deflate=*/1, o.deflate_level), path, "compressing " + c.name);
    if (c.is_flag) {
      const signed char values[] = {0, 1};
      Check(nc_put_att_schar(ncid, var, "flag_values", NC_BYTE, 2, values), path, "flag_values of " + c.name);
    } else {
      const double fill = std::numeric_limits<double>::quiet_NaN();
      Check(nc_def_var_fill(ncid, var, NC_FILL, &fill), path, "_FillValue of " + c.name);
    }
    for (const auto& [name, value] : c.attributes) PutText(ncid, var, name, value, path);
    ids.push_back(var);
  }
  return ids;
}

}  // namespace

bool NetcdfWriteOptions::IsValid(std::string* error) const {
  if (deflate_level < 1 || deflate_level > 9) {
    if (error) *error = "netCDF deflate level must be 1..9";
    return false;
  }
  if (chunk_rows == 0) {
    if (error) *error = "netCDF chunk rows must be > 0";
    return false;
  }
  return true;
}

bool IsNetcdfPath(const std::string& path) {
  return path.size() > 3 && path.compare(path.size() - 3, 3, ".nc") == 0;
}

void WriteNetcdf(const std::string& path, const NetcdfTable& table, const NetcdfWriteOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError(why);
  const std::lock_guard<std::recursive_mutex> lock(LibraryLock());
  TempNetcdf file(path);
  const int ncid = file.id();
  // (A length of 0 makes the dimension unlimited in netCDF; it reads back as 0 rows all the same.)
  int dim = -1;
  Check(nc_def_dim(ncid, table.dimension.c_str(), table.rows, &dim), path, "defining dimension " + table.dimension);
  const std::vector<int> ids = DefineColumns(ncid, dim, table, o, path);
  int trajectory = -1;
  if (!table.trajectory_id.empty()) {
    Check(nc_def_var(ncid, "trajectory", NC_STRING, 0, nullptr, &trajectory), path, "defining trajectory");
    PutText(ncid, trajectory, "cf_role", "trajectory_id", path);
    PutText(ncid, trajectory, "long_name", "deployment id", path);
  }
  for (const auto& [name, value] : table.attributes) PutText(ncid, NC_GLOBAL, name, value, path);
  Check(nc_enddef(ncid), path, "ending the definitions");
  if (trajectory >= 0) {
    const char* id = table.trajectory_id.c_str();
    Check(nc_put_var_string(ncid, trajectory, &id), path, "writing trajectory");
  }
  // Block by block, so that a year of epochs is never held a second time as columns.
  std::vector<double> values;
  std::vector<signed char> flags;
  for (std::size_t begin = 0; begin < table.rows; begin += o.chunk_rows) {
    const std::size_t count = std::min(o.chunk_rows, table.rows - begin);
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      const NetcdfColumn& column = table.columns[c];
      if (column.is_flag) {
        flags.resize(count);
        for (std::size_t i = 0; i < count; ++i) flags[i] = column.value(begin + i) != 0.0 ? 1 : 0;
        Check(nc_put_vara_schar(ncid, ids[c], &begin, &count, flags.data()), path, "writing " + column.name);
      } else {
        values.resize(count);
        for (std::size_t i = 0; i < count; ++i) values[i] = column.value(begin + i);
        Check(nc_put_vara_double(ncid, ids[c], &begin, &count, values.data()), path, "writing " + column.name);
      }
    }
  }
  file.Commit();
}

namespace {

// Reads go a block at a time in row order, so each variable's cache need hold only the chunk being read (twice
// that, for a block that straddles two), not netCDF's default 4 MiB per variable.
// Best effort: a variable whose cache cannot be set keeps the default.
void LimitChunkCaches(int ncid) {
  int n = 0;
  if (nc_inq_nvars(ncid, &n) != NC_NOERR) return;
  for (int v = 0; v < n; ++v) {
    int ndims = 0, storage = 0;
    nc_type type = NC_NAT;
    if (nc_inq_varndims(ncid, v, &ndims) != NC_NOERR || ndims != 1) continue;
    std::size_t chunk = 0, type_bytes = 0;
    if (nc_inq_var_chunking(ncid, v, &storage, &chunk) != NC_NOERR || storage != NC_CHUNKED) continue;
    if (nc_inq_vartype(ncid, v, &type) != NC_NOERR || nc_inq_type(ncid, type, nullptr, &type_bytes) != NC_NOERR) {
      continue;
    }
    nc_set_var_chunk_cache(ncid, v, 2 * chunk * type_bytes + 4096, 7, 0.75f);
  }
}

}  // namespace

NetcdfReader::NetcdfReader(const std::string& path) : path_(path), lock_(LibraryLock()) {
  // Through the one input gate first: a FIFO or device is refused before the library could block on it, and the
  // file is remembered as an input of this run (so that no output may overwrite it).
  ::close(OpenInputFile(path));
  const int status = nc_open(path.c_str(), NC_NOWRITE, &ncid_);
  if (status != NC_NOERR) {
    ncid_ = -1;
    throw InputError(At(path, 0, std::string("cannot open as netCDF (") + nc_strerror(status) +
                                     "); check that the file exists and is netCDF"));
  }
  LimitChunkCaches(ncid_);
}

NetcdfReader::~NetcdfReader() {
  if (ncid_ >= 0) nc_close(ncid_);
}

int NetcdfReader::VariableId(const std::string& name) const {
  int var = -1;
  if (nc_inq_varid(ncid_, name.c_str(), &var) == NC_NOERR) return var;
  int n = 0;
  nc_inq_nvars(ncid_, &n);
  std::string present;
  for (int v = 0; v < n; ++v) {
    char found[NC_MAX_NAME + 1] = {};
    nc_inq_varname(ncid_, v, found);
    present += std::string(present.empty() ? "" : ", ") + "'" + found + "'";
  }
  throw InputError(At(path_, 0, "no variable '" + name + "' (variables found: " + present + ")"));
}

std::size_t NetcdfReader::Length(const std::string& name) const {
  const int var = VariableId(name);
  int ndims = 0;
  Check(nc_inq_varndims(ncid_, var, &ndims), path_, "reading variable " + name);
  if (ndims != 1) {
    throw InputError(At(path_, 0, "variable '" + name + "' has " + std::to_string(ndims) +
                                      " dimensions; reckon reads one-dimensional columns along time"));
  }
  int dim = -1;
  std::size_t length = 0;
  Check(nc_inq_vardimid(ncid_, var, &dim), path_, "reading variable " + name);
  Check(nc_inq_dimlen(ncid_, dim, &length), path_, "reading variable " + name);
  return length;
}

void NetcdfReader::Doubles(const std::string& name, std::size_t begin, std::size_t count,
                           std::vector<double>* values) const {
  const int var = VariableId(name);
  values->resize(count);
  if (count == 0) return;
  Check(nc_get_vara_double(ncid_, var, &begin, &count, values->data()), path_, "reading variable " + name);
  // A declared _FillValue other than NaN (or netCDF's default fill) marks missing values too.
  double fill = 0.0;
  int no_fill = 0;
  if (nc_inq_var_fill(ncid_, var, &no_fill, &fill) == NC_NOERR && !no_fill && !std::isnan(fill)) {
    for (double& v : *values) {
      if (v == fill) v = kNaN;
    }
  }
}

std::string NetcdfReader::TextAttribute(const std::string& name, const std::string& attribute) const {
  const int var = name.empty() ? NC_GLOBAL : VariableId(name);
  std::size_t length = 0;
  nc_type type = NC_NAT;
  if (nc_inq_att(ncid_, var, attribute.c_str(), &type, &length) != NC_NOERR || type != NC_CHAR) return "";
  std::string text(length, '\0');
  Check(nc_get_att_text(ncid_, var, attribute.c_str(), text.data()), path_, "reading attribute " + attribute);
  return text;
}

namespace {

// True for the CF units of Unix time: "seconds since 1970-01-01", with or without a midnight and UTC zone.
bool IsUnixSeconds(const std::string& units) {
  const std::string prefix = "seconds since 1970-01-01";
  if (units.compare(0, prefix.size(), prefix) != 0) return false;
  std::string rest = units.substr(prefix.size());
  const std::size_t utc = rest.find("UTC");
  if (utc != std::string::npos) rest.erase(utc, 3);
  return rest.find_first_not_of(" :0TZ") == std::string::npos;
}

}  // namespace

std::vector<CollarEpoch> ReadCollarEpochsNetcdf(const std::string& path, ReadReport* report, double gap_s) {
  const NetcdfReader nc(path);
  const std::string units = nc.TextAttribute("time", "units");
  if (!IsUnixSeconds(units)) {
    throw InputError(At(path, 0, "variable 'time' has units '" + units + "'; reckon reads window starts in "
                                     "\"seconds since 1970-01-01 00:00:00\" (Unix time)"));
  }
  const std::size_t n = nc.Length("time");
  const char* const names[] = {"time", "vedba_g", "acc_x_g", "acc_y_g", "acc_z_g", "mag_x", "mag_y", "mag_z"};
  // Each variable's valid range, as epochs.csv's columns (docs/formats.md "Valid ranges").
  const std::pair<ValueRange, const char*> ranges[] = {
      {kTimeRange, "s (Unix time: 1970-01-01 to 2099-12-31 UTC)"}, {kVedbaRange_g, "g"},
      {kAccelerationRange_g, "g"}, {kAccelerationRange_g, "g"}, {kAccelerationRange_g, "g"},
      {kMagneticRange, "(any unit)"}, {kMagneticRange, "(any unit)"}, {kMagneticRange, "(any unit)"}};
  for (const char* name : names) {
    if (nc.Length(name) != n) {
      throw InputError(At(path, 0, std::string("variable '") + name + "' is not along the same dimension as 'time'"));
    }
  }
  if (n == 0) throw InputError(At(path, 0, "no epochs (the time dimension is empty)"));
  std::vector<CollarEpoch> epochs;
  epochs.reserve(n);
  std::size_t dropped = 0, gaps = 0;
  double longest_gap = 0.0;
  // Block by block, so that the columns are never held whole beside the epochs.
  constexpr std::size_t kBlock = std::size_t{1} << 16;
  std::vector<std::vector<double>> v(std::size(names));
  for (std::size_t begin = 0; begin < n; begin += kBlock) {
    const std::size_t count = std::min(kBlock, n - begin);
    for (std::size_t c = 0; c < v.size(); ++c) nc.Doubles(names[c], begin, count, &v[c]);
    for (std::size_t i = 0; i < count; ++i) {
      if (std::any_of(v.begin(), v.end(), [i](const std::vector<double>& c) { return std::isnan(c[i]); })) {
        ++dropped;  // Missing (NaN or _FillValue): the row rules drop the epoch, as in CSV.
        continue;
      }
      for (std::size_t c = 0; c < v.size(); ++c) {
        if (!ranges[c].first.Contains(v[c][i])) {
          throw InputError(At(path, 0, "epoch " + std::to_string(begin + i) + " (index along 'time'): variable '" +
                                           names[c] + "': " + OutOfRangeText(v[c][i], ranges[c].first,
                                                                               ranges[c].second) +
                                           "; correct the value, or write it as missing (NaN) to drop the epoch"));
        }
      }
      const double t = v[0][i];
      if (!epochs.empty()) {
        const double step = t - epochs.back().t_s;
        if (!(step > 0.0)) {
          throw InputError(At(path, 0, "time[" + std::to_string(begin + i) + "] = " + std::to_string(t) +
                                           " does not follow the previous epoch; sort the epochs by time"));
        }
        if (gap_s > 0.0 && step > gap_s) {
          ++gaps;
          longest_gap = std::max(longest_gap, step);
        }
      }
      epochs.push_back({t, static_cast<float>(v[1][i]), StoredVec3(v[2][i], v[3][i], v[4][i]),
                        StoredVec3(v[5][i], v[6][i], v[7][i])});
    }
  }
  report->rows_read += n;
  report->nan_rows_dropped += dropped;
  report->gaps += gaps;
  report->longest_gap_s = std::max(report->longest_gap_s, longest_gap);
  const std::string name = path + " (epochs)";
  if (dropped > 0) report->notes.push_back(name + ": dropped " + std::to_string(dropped) + " epoch(s) with a missing value");
  if (gaps > 0) {
    char text[160];
    std::snprintf(text, sizeof text, ": %zu gap(s) longer than %g s (longest %.1f s); data kept, no epoch spans a gap",
                  gaps, gap_s, longest_gap);
    report->notes.push_back(name + text);
  }
  if (epochs.empty()) throw InputError(At(path, 0, "every epoch has a missing value"));
  return epochs;
}

}  // namespace reckon
