# `run --format` writes the track in every exchange format; each is read by a reader that is not reckon's (Python's
# json, xml.etree and csv in lib/check_track_formats.py; GDAL's ogrinfo) and must hold track.csv's vertices to
# 1e-7 degrees with its animal, deployment and method. The Movebank CSV then goes back through reckon's own reader
# ([gps] layout = "movebank") as the GPS of a deployment.
include(${CMAKE_CURRENT_LIST_DIR}/lib/cli.cmake)
reckon_copy_trial(${TMP}/t1)
set(out ${TMP}/out)
file(REMOVE_RECURSE ${out})
reckon_run(EXPECT_RC 0 ARGS run ${TMP}/t1/deployment.toml --method dcdr --speed-model 4,0.1 --fixes-per-hour 12
           --format csv,geojson,gpx,kml,movebank --out ${out} OUT_VAR log)
foreach(f track.csv track.geojson track.gpx track.kml track_movebank.csv)
  reckon_expect_file(${out}/${f})
endforeach()
find_program(PYTHON3 python3 REQUIRED)
execute_process(COMMAND ${PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/lib/check_track_formats.py ${out} d01 d01-t1 dcdr
                RESULT_VARIABLE rc OUTPUT_VARIABLE check)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the exchange formats disagree with track.csv:\n${check}")
endif()

# GDAL (gdal-bin) opens each: the GeoJSON's line and fixes, the GPX's track and waypoints, the KML's placemarks.
find_program(OGRINFO ogrinfo REQUIRED)
foreach(f track.geojson track.gpx track.kml)
  execute_process(COMMAND ${OGRINFO} -ro -al -so ${out}/${f} RESULT_VARIABLE rc OUTPUT_VARIABLE info
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ogrinfo cannot read ${f}:\n${info}${err}")
  endif()
  reckon_expect_contains("${info}" "Feature Count:" "ogrinfo reads features from ${f}")
  reckon_expect_contains("${info}" "ID[\"EPSG\",4326]" "GDAL takes ${f} as WGS 84 longitude/latitude")
endforeach()
execute_process(COMMAND ${OGRINFO} -ro -al -so ${out}/track.gpx tracks OUTPUT_VARIABLE info)
reckon_expect_contains("${info}" "Feature Count: 1" "the GPX holds one track")
reckon_expect_contains("${info}" "Line String" "the GPX track is a line (GDAL: a multi-line of one segment)")

# Back in: the Movebank CSV as a deployment's GPS, one animal chosen by its individual.
file(WRITE ${TMP}/t1/movebank.toml "id = \"d01-t1-mb\"\nindividual = \"d01\"\n[files]\naccel = \"accel.csv\"\n"
     "mag = \"mag.csv\"\nmag_calibration = \"mag_cal.csv\"\n[accel]\nunits = \"g\"\naxes = [\"+y\", \"-x\", \"+z\"]\n"
     "[mag]\naxes = [\"-x\", \"-y\", \"+z\"]\ncalibration = \"recording\"\n[gps]\nfile = \"../out/track_movebank.csv\"\n"
     "layout = \"movebank\"\n")
reckon_run(EXPECT_RC 0 ARGS epochs ${TMP}/t1/movebank.toml --out ${TMP}/mb_epochs.csv OUT_VAR back)
reckon_count_lines(${out}/track.csv n)
math(EXPR points "${n} - 1")
reckon_expect_contains("${back}" "kept ${points}" "every vertex of the Movebank CSV is read back as a fix")
# Another animal than the file's is no fix at all, said so.
file(READ ${TMP}/t1/movebank.toml text)
string(REPLACE "individual = \"d01\"" "individual = \"d02\"" text "${text}")
file(WRITE ${TMP}/t1/other.toml "${text}")
reckon_run(EXPECT_RC 2 ARGS epochs ${TMP}/t1/other.toml --out ${TMP}/other.csv OUT_VAR none)
reckon_expect_contains("${none}" "no row of animal 'd02'" "a deployment of an animal the file lacks says so")
reckon_expect_contains("${none}" "'d01'" "and names the animal the file holds")

# A format reckon does not write is a usage error naming it, and no output folder is made.
reckon_run(EXPECT_RC 2 ARGS run ${TMP}/t1/deployment.toml --method dcdr --speed-model 4,0.1 --format csv,shp
           --out ${TMP}/shp OUT_VAR shp)
reckon_expect_contains("${shp}" "unknown track format 'shp'" "an unknown --format is named")
if(EXISTS ${TMP}/shp)
  message(FATAL_ERROR "a refused --format must not leave an output folder")
endif()

# The 1-σ ellipse (issue 11): the smoother gives every vertex one, the same in track.csv, the GeoJSON, the Movebank
# CSV and track.nc; DCDR (above) has none, and check_track_formats.py held its cells empty and null. Both GeoJSONs
# go through the schema below.
set(sm ${TMP}/smoother)
file(REMOVE_RECURSE ${sm})
reckon_run(EXPECT_RC 0 ARGS run ${TMP}/t1/deployment.toml --method smoother --speed-model 4,0.1 --fixes-per-hour 12
           --no-figure --format csv,geojson,gpx,kml,movebank,netcdf --out ${sm} OUT_VAR log)
execute_process(COMMAND ${PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/lib/check_track_formats.py ${sm} d01 d01-t1 smoother
                RESULT_VARIABLE rc OUTPUT_VARIABLE check)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the smoother's ellipse disagrees between the formats:\n${check}")
endif()
file(STRINGS ${sm}/track.csv header LIMIT_COUNT 1)
reckon_expect_contains("${header}" "sigma_m,sigma_major_m,sigma_minor_m,ellipse_azimuth_deg" "track.csv's columns")
find_program(NCDUMP ncdump REQUIRED)
execute_process(COMMAND ${NCDUMP} -h ${sm}/track.nc OUTPUT_VARIABLE nc)
foreach(v sigma_major_m sigma_minor_m ellipse_azimuth_deg)
  reckon_expect_contains("${nc}" "double ${v}(time)" "track.nc holds ${v}")
endforeach()
reckon_expect_contains("${nc}" "ellipse_azimuth_deg:units = \"degree\"" "the azimuth's CF unit")

# Schemas (issue 11): the GPX against a subset of GPX 1.1 written from the specification's rules
# (lib/gpx11_subset.xsd, with xmllint from libxml2-utils), the GeoJSON against a JSON Schema of RFC 7946 and
# reckon's properties (lib/track_geojson.schema.json, with python3-jsonschema). Each schema must also refuse a
# spoiled copy, so that one admitting anything fails here.
find_program(XMLLINT xmllint REQUIRED)
set(xsd ${CMAKE_CURRENT_LIST_DIR}/lib/gpx11_subset.xsd)
execute_process(COMMAND ${XMLLINT} --noout --schema ${xsd} ${out}/track.gpx RESULT_VARIABLE rc ERROR_VARIABLE why)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "track.gpx does not validate against the GPX 1.1 subset:\n${why}")
endif()
file(READ ${out}/track.gpx gpx)
foreach(spoil "</trk>;</trk><wpt lat=\"0\" lon=\"0\"/>;a waypoint after the track"
              "lon=\";lon=\"180.0\" x=\";a longitude of 180 (GPX: lon < 180) and a stray attribute"
              " version=\"1.1\"; version=\"1.0\";GPX 1.0's version")
  list(GET spoil 0 from)
  list(GET spoil 1 to)
  list(GET spoil 2 what)
  string(REPLACE "${from}" "${to}" bad "${gpx}")
  file(WRITE ${TMP}/spoiled.gpx "${bad}")
  execute_process(COMMAND ${XMLLINT} --noout --schema ${xsd} ${TMP}/spoiled.gpx RESULT_VARIABLE rc ERROR_QUIET)
  if(rc EQUAL 0)
    message(FATAL_ERROR "the GPX schema admits ${what}")
  endif()
endforeach()
foreach(geojson ${out}/track.geojson ${sm}/track.geojson)
  execute_process(COMMAND ${PYTHON3} ${CMAKE_CURRENT_LIST_DIR}/lib/check_schemas.py
                          ${CMAKE_CURRENT_LIST_DIR}/lib/track_geojson.schema.json ${geojson}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE why)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${geojson} and its JSON Schema: ${why}")
  endif()
endforeach()
