// A calibration dataset: raw triad readings per station, and where present
// the stand angles, temperatures and times (docs/formats.md, "Dataset").
#ifndef INCAL_DATASET_H_
#define INCAL_DATASET_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "incal/axes.h"
#include "incal/geometry.h"

namespace incal {

struct Dataset {
  std::string path;                 // where it was read from, for messages
  std::vector<std::string> station;  // station ids
  std::vector<size_t> line;          // source line of each station
  bool has_gravity = false, has_magnetic = false, has_angles = false, has_temp = false,
       has_time = false;
  std::vector<double> raw_g, raw_b;  // 3 per station, tool axes (after the axis map)
  std::vector<StandAngles> angles;
  std::vector<double> temp, time;
  // `# key: value` comment lines before the header (e.g. `# serial: MWD-0412`).
  std::map<std::string, std::string> metadata;
  // Further columns read as text when a job asks for them (DatasetSpec::
  // text_columns), e.g. compare's leave-group-out `run` column.
  std::map<std::string, std::vector<std::string>> text;

  size_t size() const { return station.size(); }
};

// Which columns a job needs; a missing required column is a DataError.
struct DatasetRequirements {
  bool gravity = false, magnetic = false, angles = false, temp = false;
};

struct DatasetSpec {
  std::string path;                            // absolute or relative to the working directory
  std::map<std::string, std::string> columns;  // incal name -> name in the file
  AxisMap axes;
  uint64_t max_bytes = 4096ull << 20;  // dataset.max_mb; larger files are refused
  std::vector<std::string> text_columns;  // required extra columns, kept as text
};

// Reads a dataset CSV. Errors name the file, line and column.
Dataset ReadDataset(const DatasetSpec& spec, const DatasetRequirements& need);
// The same from lines already open (spec.path names them in messages).
class LineSource;
Dataset ParseDataset(LineSource& lines, const DatasetSpec& spec, const DatasetRequirements& need);

}  // namespace incal

#endif  // INCAL_DATASET_H_
