// ReadDeployment: the TOML description is checked key by key (typos and wrong types stop with the TOML line), the
// streams are read by core/readers and mapped into the collar frame by core/axes.
#include "core/io/deployment.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <utility>
#include <vector>

#include "core/error.h"
#include "core/io/axes.h"
#include "core/io/movebank.h"
#include "core/io/netcdf_io.h"
#include "core/io/ranges.h"
#include "core/io/readers.h"
#include "core/io/section_keys.h"
#include "core/io/time_parse.h"
#include "core/io/toml_file.h"

namespace reckon {
namespace {

namespace fs = std::filesystem;

std::string Resolve(const fs::path& base, const std::string& relative) {
  const fs::path p(relative);
  return (p.is_absolute() ? p : base / p).lexically_normal().string();
}

void ApplySettingsOverrides(const ReadOverrides& o, DeploymentSettings* s) {
  if (!std::isnan(o.epoch_s)) s->epoch_s = o.epoch_s;
  if (!std::isnan(o.max_h_acc_m)) s->max_h_acc_m = o.max_h_acc_m;
  if (!std::isnan(o.gap_s)) s->gap_s = o.gap_s;
  if (!std::isnan(o.stationary_vedba_g)) s->stationary_vedba_g = o.stationary_vedba_g;
}

void CheckSettings(const DeploymentSettings& s, const std::string& where) {
  std::string error;
  if (!IsValidSettings(s, &error)) throw InputError(where + ": " + error);
}

// The checks every deployment passes, whatever it was read from.
void CheckStreams(const Deployment& d) {
  const std::string who = "deployment '" + d.id + "' (" + d.source + ")";
  const bool accel = !d.accel_g.empty(), mag = !d.mag.empty(), epochs = !d.collar_epochs.empty();
  if (accel && !mag && !epochs) {
    throw InputError(who + ": an accelerometer but no magnetometer; heading needs the magnetometer: add "
                           "files.mag (or give on-collar epochs with files.epochs)");
  }
  if (mag && !accel && !epochs) {
    throw InputError(who + ": a magnetometer but no accelerometer; speed and tilt need the accelerometer: add "
                           "files.accel (or give on-collar epochs with files.epochs)");
  }
  if (!accel && !mag && !epochs) {
    throw InputError(who + ": no sensor data for dead reckoning; add files.accel and files.mag, or files.epochs");
  }
}

void NoteAxes(const std::string& stream, const AxisMapping& m, Deployment* d) {
  d->report.notes.push_back(d->source + ": " + stream + " axes " + ToString(m) + " (collar x, y, z = these sensor axes)" +
                            (m.IsIdentity() ? "; identity: set axes if the sensor is not mounted x forward, z down"
                                            : ""));
}

void NoteNoGps(Deployment* d) {
  if (d->gps.empty()) {
    d->report.notes.push_back(d->source + ": no GPS fixes; positions are unobservable without at least one fix");
  }
}

// Which calibration source, given what was declared and whether a recording file exists.
MagCalibrationSource ChooseCalibration(const std::optional<std::string>& declared, const std::string& where,
                                       bool has_recording) {
  if (declared) return ParseMagCalibrationSource(*declared, where);
  return has_recording ? MagCalibrationSource::kSeparateRecording : MagCalibrationSource::kDeployment;
}

Vec3Series ReadCalibrationRecording(const std::string& path, const AxisMapping& mag_axes, double gap_s,
                                    ReadReport* report) {
  Vec3ReadOptions o;
  o.stream = "mag_calibration";
  o.gap_s = gap_s;
  Vec3Series s = ReadVec3Csv(path, o, report);
  ApplyAxisMapping(mag_axes, &s);
  return s;
}

Deployment ReadPhyphoxDirect(const std::string& folder, const ReadOverrides& overrides) {
  Deployment d;
  fs::path p = fs::path(folder).lexically_normal();
  if (!p.has_filename()) p = p.parent_path();  // "walk/" -> "walk".
  d.id = p.filename().string();
  d.individual = d.id;
  d.source = folder;
  ApplySettingsOverrides(overrides, &d.settings);
  CheckSettings(d.settings, folder);
  if (!overrides.accel_units.empty() && overrides.accel_units != "m/s2") {
    throw InputError(folder + ": phyphox writes acceleration in m/s²; drop --accel-units " + overrides.accel_units);
  }
  d.settings.mag_calibration = overrides.mag_calibration.value_or(MagCalibrationSource::kDeployment);
  if (d.settings.mag_calibration == MagCalibrationSource::kSeparateRecording) {
    throw InputError(folder + ": --mag-calibration recording needs a calibration file, which a phyphox folder "
                              "does not name; write a TOML description with files.mag_calibration");
  }
  const AxisMapping accel_axes =
      overrides.accel_axes.empty() ? AxisMapping{} : ParseAxisMapping(overrides.accel_axes, "--accel-axes");
  const AxisMapping mag_axes =
      overrides.mag_axes.empty() ? accel_axes : ParseAxisMapping(overrides.mag_axes, "--mag-axes");
  PhyphoxRecording rec = ReadPhyphoxFolder(folder, d.settings.gap_s, &d.report);
  d.gps = std::move(rec.gps);
  d.accel_g = std::move(rec.accel_g);
  d.mag = std::move(rec.mag);
  ApplyAxisMapping(accel_axes, &d.accel_g);
  ApplyAxisMapping(mag_axes, &d.mag);
  NoteAxes("accel", accel_axes, &d);
  NoteAxes("mag", mag_axes, &d);
  NoteNoGps(&d);
  CheckStreams(d);
  return d;
}

const std::vector<std::string> kTopKeys = {"id", "individual", "trial", "format", "time_zone", "epoch_s", "max_h_acc_m",
                                           "stationary_vedba_g", "gap_s", "declination_deg", "files", "accel", "mag",
                                           "gps"};

}  // namespace

bool IsValidSettings(const DeploymentSettings& s, std::string* error) {
  const auto check = [error](const char* key, double v, const ValueRange& range, const char* unit) {
    if (range.Contains(v)) return true;
    *error = std::string(key) + ": " + OutOfRangeText(v, range, unit);
    return false;
  };
  if (!check("epoch_s", s.epoch_s, kEpochRange_s, "s") ||
      !check("max_h_acc_m", s.max_h_acc_m, kMaxHorizontalAccuracyRange_m, "m") ||
      !check("stationary_vedba_g", s.stationary_vedba_g, kStationaryVedbaRange_g, "g") ||
      !check("gap_s", s.gap_s, kGapRange_s, "s") ||
      !check("declination_deg", s.declination_deg, kDeclinationRange_deg, "degrees")) {
    return false;
  }
  if (s.gap_s < s.epoch_s) {
    *error = "gap_s (" + ShownNumber(s.gap_s) + " s) is shorter than epoch_s (" + ShownNumber(s.epoch_s) +
             " s): an epoch must fit between two gaps; raise gap_s";
    return false;
  }
  return true;
}

namespace {

// A deployment description being read: its file, its folder, its format and its sections.
struct Description {
  const std::string& path;
  fs::path base;
  std::string format;
  TomlSection files, accel, mag, gps;
  std::string individual;  // As the description names it ("" where it does not: the id stands in).
  std::string time_zone;   // The collar clock's zone for calendar stamps ("" = UTC; time_parse.h ClockZone).
};

// The top-level keys: id, individual, trial, the format (returned) and the settings, with the overrides applied.
std::string ReadTopKeys(const TomlSection& top, const std::string& path, const ReadOverrides& overrides,
                        Deployment* d) {
  top.CheckKeys(kTopKeys, "");
  d->source = path;
  const std::optional<std::string> id = top.String("id");
  if (!id || id->empty()) {
    throw InputError(At(path, 0, "missing key 'id': every deployment needs a unique name, e.g. id = \"dog3-t2\""));
  }
  CheckDeploymentId(*id, path, top.Line("id"));
  d->id = *id;
  d->individual = top.String("individual").value_or(d->id);
  d->trial = top.String("trial").value_or("");
  const std::string format = top.String("format").value_or("reckon");
  if (format != "reckon" && format != "columns" && format != "phyphox") {
    throw InputError(At(path, top.Line("format"),
                        "format '" + format + "' is not one of \"reckon\", \"columns\", \"phyphox\""));
  }
  DeploymentSettings& settings = d->settings;
  settings.epoch_s = top.Number("epoch_s", kEpochRange_s, "s").value_or(settings.epoch_s);
  settings.max_h_acc_m = top.Number("max_h_acc_m", kMaxHorizontalAccuracyRange_m, "m").value_or(settings.max_h_acc_m);
  settings.stationary_vedba_g =
      top.Number("stationary_vedba_g", kStationaryVedbaRange_g, "g").value_or(settings.stationary_vedba_g);
  settings.gap_s = top.Number("gap_s", kGapRange_s, "s").value_or(settings.gap_s);
  settings.declination_deg =
      top.Number("declination_deg", kDeclinationRange_deg, "degrees").value_or(settings.declination_deg);
  ApplySettingsOverrides(overrides, &settings);
  CheckSettings(settings, path);
  return format;
}

// Each section holds only the keys its format reads.
void CheckSectionKeys(const Description& desc) {
  const std::string for_format = " (format = \"" + desc.format + "\")";
  if (desc.format == "phyphox") {
    desc.files.CheckKeys({"folder", "mag_calibration", "truth"}, for_format);
    desc.accel.CheckKeys({"axes"}, for_format);
    desc.mag.CheckKeys({"axes", "calibration"}, for_format);
    desc.gps.CheckKeys({}, for_format);
    return;
  }
  desc.files.CheckKeys({"gps", "accel", "mag", "epochs", "mag_calibration", "truth"}, for_format);
  std::vector<std::string> accel_keys = {"file", "units", "axes", "rate_hz", "skip_lines"};
  accel_keys.insert(accel_keys.end(), std::begin(kDepthKeys), std::end(kDepthKeys));
  std::vector<std::string> mag_keys = {"file", "axes", "rate_hz", "calibration", "skip_lines"};
  std::vector<std::string> gps_keys = {"file", "skip_lines", "layout"};
  const bool movebank_gps = StreamLayout(desc.gps, desc.path, "gps.csv") == "movebank";
  const bool movebank_accel = StreamLayout(desc.accel, desc.path, "accel.csv") == "movebank";
  const bool movebank_mag = StreamLayout(desc.mag, desc.path, "mag.csv") == "movebank";
  if (desc.format == "columns") {
    for (const char* k : {"time_columns", "time_format", "columns", "delimiter", "decimal"}) {
      accel_keys.push_back(k);
      mag_keys.push_back(k);
    }
    for (const char* k : {"time_columns", "time_format", "delimiter", "decimal", "lat_column", "lon_column", "h_acc_column", "hdop_column", "uere_m",
                          "speed_column", "speed_acc_column", "course_column", "course_acc_column"}) {
      gps_keys.push_back(k);
    }
  }
  const std::string for_movebank = " (layout = \"movebank\")";
  desc.accel.CheckKeys(movebank_accel ? MovebankAccelKeys() : accel_keys, movebank_accel ? for_movebank : for_format);
  desc.mag.CheckKeys(movebank_mag ? MovebankMagKeys() : mag_keys, movebank_mag ? for_movebank : for_format);
  desc.gps.CheckKeys(movebank_gps ? MovebankGpsKeys() : gps_keys, movebank_gps ? for_movebank : for_format);
}

// A stream's file: [stream] file, else [files] stream.
std::optional<std::string> StreamFile(const Description& desc, const TomlSection& section, const char* key) {
  std::optional<std::string> own = section.String("file");
  std::optional<std::string> listed = desc.files.String(key);
  if (own && listed) {
    throw InputError(At(desc.path, section.Line("file"), section.Key("file") + " and [files] " + key +
                                                             " both name a file; keep one"));
  }
  if (own) return Resolve(desc.base, *own);
  if (listed) return Resolve(desc.base, *listed);
  return std::nullopt;
}

// How the accelerometer or magnetometer CSV is read, from its section.
Vec3ReadOptions Vec3Options(const Description& desc, const TomlSection& section, const char* stream, double gap_s) {
  Vec3ReadOptions o;
  o.stream = stream;
  o.gap_s = gap_s;
  o.rate_hz = section.Number("rate_hz").value_or(0.0);
  o.skip_lines = section.Lines("skip_lines");
  o.time_zone = desc.time_zone;
  if (desc.format == "columns") {
    o.time_columns = section.StringList("time_columns").value_or(std::vector<std::string>{"time"});
    o.time_format = section.String("time_format").value_or("");
    o.dialect = StreamDialect(section, desc.path);
    const std::optional<std::vector<std::string>> names = section.StringList("columns");
    if (!names || names->size() != 3) {
      throw InputError(At(desc.path, section.Line("columns"),
                          section.Key("columns") + ": format = \"columns\" needs the three value columns, "
                                                   "e.g. columns = [\"AccX\", \"AccY\", \"AccZ\"]"));
    }
    o.value_columns = {(*names)[0], (*names)[1], (*names)[2]};
  }
  std::string error;
  if (!o.IsValid(&error)) throw InputError(At(desc.path, section.Line("rate_hz"), error));
  return o;
}

// How the GPS CSV is read, from [gps].
GpsReadOptions GpsOptions(const Description& desc) {
  const TomlSection& gps = desc.gps;
  // A Movebank export: its attribute names, its gps rows, and the animal this description is about.
  if (StreamLayout(gps, desc.path, "gps.csv") == "movebank") return MovebankGpsOptions(gps, desc.individual);
  GpsReadOptions o;
  o.skip_lines = gps.Lines("skip_lines");
  o.time_zone = desc.time_zone;
  if (desc.format == "columns") {
    o.time_columns = gps.StringList("time_columns").value_or(std::vector<std::string>{"time"});
    o.time_format = gps.String("time_format").value_or("");
    o.dialect = StreamDialect(gps, desc.path);
    ReadHdopKeys(gps, desc.path, &o);
    o.lat_column = gps.String("lat_column").value_or(o.lat_column);
    o.lon_column = gps.String("lon_column").value_or(o.lon_column);
    // Declared layouts name what they have: an optional column is absent unless declared, and a declared
    // one must exist.
    o.h_acc_column = gps.String("h_acc_column").value_or("");
    o.speed_column = gps.String("speed_column").value_or("");
    o.speed_acc_column = gps.String("speed_acc_column").value_or("");
    o.course_column = gps.String("course_column").value_or("");
    o.course_acc_column = gps.String("course_acc_column").value_or("");
    o.require_named_columns = true;
  }
  return o;
}

// The streams of a "reckon" or "columns" description: accelerometer, magnetometer, GPS and on-collar epochs.
void ReadCsvStreams(const Description& desc, const ReadOverrides& overrides, unsigned threads, Deployment* d) {
  const std::string& path = desc.path;
  const std::optional<std::string> accel_file = StreamFile(desc, desc.accel, "accel");
  if (accel_file && StreamLayout(desc.accel, path, "accel.csv") == "movebank") {
    const EobsReadOptions o =
        MovebankAccelOptions(desc.accel, desc.individual, d->settings.gap_s, overrides.accel_units);
    d->accel_g = ReadEobsAccelerations(*accel_file, o, &d->report);
  } else if (const std::optional<std::string>& f = accel_file) {
    Vec3ReadOptions o = Vec3Options(desc, desc.accel, "accel", d->settings.gap_s);
    o.units = !overrides.accel_units.empty() ? overrides.accel_units : desc.accel.String("units").value_or("g");
    o.units_key = !overrides.accel_units.empty() ? "--accel-units" : "[accel] units in " + path;
    if (o.units != "g" && o.units != "m/s2") {
      throw InputError(At(path, desc.accel.Line("units"), "[accel] units '" + o.units + "' is not \"g\" or \"m/s2\""));
    }
    ReadDepthKeys(desc.accel, path, &o, &d->depth.rate_window_s);
    d->accel_g = ReadVec3Csv(*f, o, &d->report, &d->depth);
  }
  if (const std::optional<std::string> f = StreamFile(desc, desc.mag, "mag")) {
    const bool movebank = StreamLayout(desc.mag, path, "mag.csv") == "movebank";
    const Vec3ReadOptions o = movebank ? MovebankMagOptions(desc.mag, desc.individual, d->settings.gap_s)
                                       : Vec3Options(desc, desc.mag, "mag", d->settings.gap_s);
    if (movebank && HoldsMagnetometerBursts(*f, o)) {
      d->mag = ReadMagnetometerBursts(*f, {desc.individual, d->settings.gap_s, o.skip_lines, ""}, &d->report);
    } else {
      d->mag = ReadVec3Csv(*f, o, &d->report);
    }
  }
  if (const std::optional<std::string> f = StreamFile(desc, desc.gps, "gps")) {
    d->gps = ReadGpsCsv(*f, GpsOptions(desc), &d->report);
  }
  if (const std::optional<std::string> f = desc.files.String("epochs")) {
    const std::string epochs = Resolve(desc.base, *f);
    d->collar_epochs = IsNetcdfPath(epochs) ? ReadCollarEpochsNetcdf(epochs, &d->report, d->settings.gap_s)
                                            : ReadCollarEpochsCsv(epochs, &d->report, d->settings.gap_s,
                                                                  ParallelRead{threads});
  }
}

// The streams of a "phyphox" description: the export folder it names.
void ReadPhyphoxStreams(const Description& desc, const ReadOverrides& overrides, Deployment* d) {
  if (!overrides.accel_units.empty() && overrides.accel_units != "m/s2") {
    throw InputError(desc.path + ": phyphox writes acceleration in m/s²; drop --accel-units " + overrides.accel_units);
  }
  const std::string folder = Resolve(desc.base, desc.files.String("folder").value_or("."));
  PhyphoxRecording rec = ReadPhyphoxFolder(folder, d->settings.gap_s, &d->report);
  d->gps = std::move(rec.gps);
  d->accel_g = std::move(rec.accel_g);
  d->mag = std::move(rec.mag);
}

// The magnetometer calibration source (the command line wins), and the truth file if one is named. Returns the
// calibration recording's file, if any.
std::optional<std::string> ReadCalibrationAndTruth(const Description& desc, const ReadOverrides& overrides,
                                                   Deployment* d) {
  const std::string& path = desc.path;
  const std::optional<std::string> calibration_file = desc.files.String("mag_calibration");
  d->settings.mag_calibration =
      overrides.mag_calibration
          ? *overrides.mag_calibration
          : ChooseCalibration(desc.mag.String("calibration"),
                              At(path, desc.mag.Line("calibration"), "[mag] calibration"),
                              calibration_file.has_value());
  if (d->settings.mag_calibration == MagCalibrationSource::kSeparateRecording && !calibration_file) {
    throw InputError(At(path, desc.mag.Line("calibration"),
                        "[mag] calibration = \"recording\" but [files] has no mag_calibration; add the calibration "
                        "recording's file or set calibration = \"deployment\""));
  }
  if (const std::optional<std::string> truth = desc.files.String("truth")) {
    d->truth_file = Resolve(desc.base, *truth);
    if (!fs::exists(d->truth_file)) {
      throw InputError(At(path, desc.files.Line("truth"), "[files] truth: no file " + d->truth_file));
    }
  }
  return calibration_file;
}

}  // namespace

std::vector<std::string> DeploymentFiles(const std::string& path) {
  std::vector<std::string> files;
  const auto add = [&files](const fs::path& f) {
    const std::string name = f.lexically_normal().string();
    std::error_code ec;
    if (fs::is_regular_file(name, ec) && std::find(files.begin(), files.end(), name) == files.end()) {
      files.push_back(name);
    }
  };
  const auto add_phyphox = [&add](const fs::path& folder) {
    for (const char* f : {"Accelerometer.csv", "Magnetometer.csv", "Location.csv", "meta/time.csv"}) add(folder / f);
  };
  if (fs::is_directory(path)) {
    add_phyphox(path);
    return files;
  }
  add(path);
  if (!fs::exists(path)) return files;
  const toml::table root = ParseTomlFile(path, "a deployment description");
  const fs::path base = fs::path(path).parent_path();
  const auto named = [&root](const char* section, const char* key) -> std::optional<std::string> {
    const toml::table* t = root[section].as_table();
    if (t == nullptr) return std::nullopt;
    return (*t)[key].value<std::string>();
  };
  if (root["format"].value_or(std::string("reckon")) == "phyphox") {
    add_phyphox(Resolve(base, named("files", "folder").value_or(".")));
  }
  for (const char* stream : {"accel", "mag", "gps"}) {
    if (const auto f = named(stream, "file")) add(Resolve(base, *f));
    if (const auto f = named("files", stream)) add(Resolve(base, *f));
  }
  for (const char* key : {"epochs", "mag_calibration", "truth"}) {
    if (const auto f = named("files", key)) add(Resolve(base, *f));
  }
  return files;
}

Deployment ReadDeployment(const std::string& path, const ReadOverrides& overrides, unsigned threads) {
  if (fs::is_directory(path)) return ReadPhyphoxDirect(path, overrides);
  if (!fs::exists(path)) {
    throw InputError(At(path, 0, "no such file or folder; give a deployment description (.toml) or a phyphox "
                                 "export folder"));
  }
  const toml::table root = ParseTomlFile(path, "a deployment description");
  const std::string file = path;
  TomlSection top(&root, "", &file);
  Deployment d;
  const std::string format = ReadTopKeys(top, path, overrides, &d);
  const Description desc{path, fs::path(path).parent_path(), format, TomlSubSection(root, "files", &file),
                         TomlSubSection(root, "accel", &file), TomlSubSection(root, "mag", &file),
                         TomlSubSection(root, "gps", &file), top.String("individual").value_or(""),
                         top.String("time_zone").value_or("")};
  if (!desc.time_zone.empty()) {
    if (format == "phyphox") {
      throw InputError(At(path, top.Line("time_zone"), "time_zone: a phyphox export is timed by the phone's system "
                                                       "clock in Unix seconds (meta/time.csv), which are UTC; "
                                                       "remove time_zone"));
    }
    const ClockZone zone(desc.time_zone, At(path, top.Line("time_zone"), "time_zone: "));  // Unknown: stops here.
    (void)zone;
    d.report.notes.push_back(path + ": calendar times without a zone of their own are in " + desc.time_zone +
                             " and converted to UTC");
  }
  CheckSectionKeys(desc);

  // Axes: the command line wins; the magnetometer follows the accelerometer unless its own axes are given.
  const std::optional<std::string> accel_spec =
      !overrides.accel_axes.empty() ? std::optional<std::string>(overrides.accel_axes) : desc.accel.Axes("axes");
  const std::optional<std::string> mag_spec =
      !overrides.mag_axes.empty() ? std::optional<std::string>(overrides.mag_axes) : desc.mag.Axes("axes");
  const std::string accel_where =
      !overrides.accel_axes.empty() ? "--accel-axes" : At(path, desc.accel.Line("axes"), "[accel] axes");
  const std::string mag_where =
      !overrides.mag_axes.empty() ? "--mag-axes" : At(path, desc.mag.Line("axes"), "[mag] axes");
  const AxisMapping accel_axes = accel_spec ? ParseAxisMapping(*accel_spec, accel_where) : AxisMapping{};
  const AxisMapping mag_axes = mag_spec ? ParseAxisMapping(*mag_spec, mag_where) : accel_axes;

  const std::optional<std::string> calibration_file = ReadCalibrationAndTruth(desc, overrides, &d);
  if (format == "phyphox") {
    ReadPhyphoxStreams(desc, overrides, &d);
  } else {
    ReadCsvStreams(desc, overrides, threads, &d);
  }
  ApplyAxisMapping(accel_axes, &d.accel_g);
  ApplyAxisMapping(mag_axes, &d.mag);
  if (calibration_file) {
    d.mag_calibration = ReadCalibrationRecording(Resolve(desc.base, *calibration_file), mag_axes, d.settings.gap_s,
                                                 &d.report);
  }
  if (!d.accel_g.empty()) NoteAxes("accel", accel_axes, &d);
  if (!d.mag.empty()) NoteAxes("mag", mag_axes, &d);
  NoteNoGps(&d);
  CheckStreams(d);
  return d;
}

}  // namespace reckon
