#include <aof/field_evaluator.h>
#include <aof/field_io.h>
#include <aof/points_csv.h>

#include <cstdio>
#include <string>

#include "commands.h"
#include "util/atomic_file.h"

namespace aof {

void runQuery(const QueryCommand& command) {
  checkOutputPaths({command.output}, {command.field, command.points});
  const FieldEvaluator evaluator(readField(command.field));
  PointsCsvReader reader(command.points);
  std::string output = std::string(kPointsCsvHeader) + ",ao\n";
  ReceiverPoint point;
  char ao[32];
  while (reader.next(point)) {
    for (const auto& field : point.text) output += field + ",";
    std::snprintf(ao, sizeof ao, "%.7g\n", evaluator.occlusion(point.position, point.normal));
    output += ao;
  }
  if (command.output.empty()) {
    std::fwrite(output.data(), 1, output.size(), stdout);
  } else {
    writeFileAtomically(command.output, output);
  }
}

}  // namespace aof
