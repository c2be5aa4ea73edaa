// netCDF-4 beside CSV for the large files (epochs, tracks): columnar, chunked and deflate-compressed, with units
// and CF conventions as attributes, readable from R (ncdf4), Python (netCDF4, xarray) and MATLAB (ncread).
// docs/formats.md, "netCDF", lists the variables and attributes.
#pragma once

#include <cstddef>
#include <functional>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "core/types.h"

namespace reckon {

/// Text attributes, in the order they are written.
using NetcdfAttributes = std::vector<std::pair<std::string, std::string>>;

/// One variable along the table's dimension.
struct NetcdfColumn {
  std::string name;
  /// A 0/1 flag stored as a byte with flag_values 0, 1; otherwise a double with _FillValue NaN (missing).
  bool is_flag = false;
  NetcdfAttributes attributes;  ///< units, long_name, standard_name, ... (CF names).
  /// The value at row i (for a flag, nonzero = 1). Called once per row, in row order, in blocks of chunk_rows.
  std::function<double(std::size_t)> value;
};

/// A table: every column has `rows` values along one dimension.
struct NetcdfTable {
  std::string dimension = "time";
  std::size_t rows = 0;
  std::vector<NetcdfColumn> columns;
  NetcdfAttributes attributes;  ///< Global attributes (Conventions, title, source, ...).
  /// When set, a scalar string variable `trajectory` with cf_role = "trajectory_id" names the path (CF's single
  /// trajectory feature type).
  std::string trajectory_id;
};

struct NetcdfWriteOptions {
  /// zlib level, 1..9. After the shuffle filter level 1 comes within 2-4 % of level 9's size at a third to two
  /// thirds of its time (docs/performance.md).
  int deflate_level = 1;
  /// Rows per chunk (and per write): 65,536 doubles are 512 KiB, large enough for deflate, small enough that
  /// reading a day of a year-long file touches few chunks.
  std::size_t chunk_rows = std::size_t{1} << 16;

  bool IsValid(std::string* error) const;
};

/// Writes `table` as a netCDF-4 file: under a temporary name, then renamed onto `path`, so that no half-written file
/// is ever seen under its name. Throws InputError naming the path on any failure.
void WriteNetcdf(const std::string& path, const NetcdfTable& table, const NetcdfWriteOptions& options = {});

/// True if `path` names a netCDF file (ends in .nc).
bool IsNetcdfPath(const std::string& path);

/// Reads a netCDF file's double variables along one dimension. A reader holds the library to its thread (netCDF-C is
/// not thread-safe): other threads wait until it is destroyed. Throws InputError naming the file (and the variable)
/// when it cannot be opened, a variable is missing (listing those present) or not one-dimensional.
class NetcdfReader {
 public:
  explicit NetcdfReader(const std::string& path);
  ~NetcdfReader();
  NetcdfReader(const NetcdfReader&) = delete;
  NetcdfReader& operator=(const NetcdfReader&) = delete;

  /// Length of the one-dimensional variable `name`.
  std::size_t Length(const std::string& name) const;
  /// Values [begin, begin + count) of the one-dimensional variable `name`, converted to double (missing values,
  /// those equal to its _FillValue, as NaN), into *values (resized to count).
  void Doubles(const std::string& name, std::size_t begin, std::size_t count, std::vector<double>* values) const;
  /// Text attribute `attribute` of variable `name` ("" for a global attribute); "" when absent.
  std::string TextAttribute(const std::string& name, const std::string& attribute) const;

 private:
  int VariableId(const std::string& name) const;
  std::string path_;
  std::unique_lock<std::recursive_mutex> lock_;  // Held for the reader's life (netCDF-C is not thread-safe).
  int ncid_ = -1;
};

/// Reads on-collar 2 s epochs from netCDF, as ReadCollarEpochsCsv does from CSV: variables time (seconds since
/// 1970-01-01, window starts), vedba_g, acc_x_g, acc_y_g, acc_z_g, mag_x, mag_y, mag_z. Rows with a missing value
/// are dropped and counted, gaps longer than gap_s counted; times must increase (InputError naming the file and the
/// row otherwise).
std::vector<CollarEpoch> ReadCollarEpochsNetcdf(const std::string& path, ReadReport* report, double gap_s = 5.0);

}  // namespace reckon
