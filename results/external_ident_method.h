// An identification method that is the user's own program: per flight and input, vodoe writes
// the series to an HDF5 file, runs the command of the analysis.ident.methods entry (no shell, its
// own process group, a time limit: doe/child_process.h) and reads the model back from the JSON
// file the program wrote. The runner then scores it as it scores the built-in methods.
//
//   analysis:
//     ident:
//       methods: [po-moesp, {name: mine, command: [python3, my_ident.py, "{in}", "{out}"], order: 3, timeout: 30}]
//
//   results::EnableExternalCommandMethods();   // once, before the scenario is parsed (the CLI does it)
//
// The input file, "{in}" (format "vodoe-ident-input", version 1; row-major datasets as every vodoe
// HDF5 file — h5py and C++ read them as written, MATLAB h5read and Octave load transposed):
//   /u              T × m   the input (analysis.ident.inputs: VO or true position), attr units, frame, name
//   /y              T × l   the output, the VO error (VO − true position), attr units, frame
//   /t              T       s, k / rate
//   /true_position  T × m   the true position (the reference r of the loop u = r + y when u is the VO position)
//   /rate           scalar  Hz
//   /order          scalar  the model order asked for (0 = the method's choice)
//   /level_values   F       the run's factor levels, in the design's order (NaN for a qualitative factor)
//   root attributes: format, version, flight ("c0-r3"), input, method, rate, order, block_rows,
//                    feedthrough (0/1), level_names, level_units, level_labels (F strings each)
// Only numeric datasets, so that Octave's `load` reads the file whole (it stops at a string dataset).
// The answer, "{out}": a JSON object
//   {"A": [[…], …], "B": …, "C": …, "K": …, "innovation_cov": …,   (matrices as arrays of rows)
//    "D": … (optional, 0 when absent), "x0": [ … ] (optional: the predictor's x̂(0), else 0),
//    "singular_values": [ … ] (optional)}
// or {"error": "why there is no model"}. The other placeholders: "{order}", "{dir}" (the folder of
// this flight's files, also the command's working directory is vodoe's own).
//
// A failure — the command could not start, exited non-zero, was killed, outlived its timeout, wrote
// no answer, malformed JSON, wrong matrix sizes, a value that is not finite, a Σe that is not
// positive definite — is that flight's identification failure (the reason a sentence ending with
// where the files are); its folder WORK/<flight>.<method>.<input>/ (in.h5, out.json, stdout.txt,
// stderr.txt) is kept, that of a flight that succeeded removed. The command runs with
// OMP_NUM_THREADS, OPENBLAS_NUM_THREADS and MKL_NUM_THREADS set to 1 unless vodoe's environment
// sets them: vodoe already runs one command per thread, and a threaded BLAS could change the last
// bits of a result with the machine's load.
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "doe/identification_method.h"
#include "doe/identification_method_registry.h"

namespace vodoe::results {

// Installs the factory of external command methods (doe::SetExternalCommandMethodFactory). Idempotent.
void EnableExternalCommandMethods();

// The method of one analysis.ident.methods entry with a command; `context.work_dir` holds the
// flights' folders (empty: a fresh folder under the temporary folder, created here).
// Throws std::invalid_argument for a spec without a command, std::runtime_error when the folder
// cannot be created.
std::unique_ptr<doe::IdentificationMethod> MakeExternalCommandMethod(const doe::IdentMethodSpec& spec,
                                                                     const doe::IdentificationContext& context);

// The input file of a series (the layout above); `method` names the entry. Throws std::runtime_error
// naming the path when it cannot be written.
void WriteIdentificationInput(const std::string& path, const doe::IdentificationSeries& series, const std::string& method);

// The model of an answer file; throws std::runtime_error with the reason (not JSON, a missing or
// malformed matrix, the method's own "error"). Sizes are checked by doe::CheckIdentifiedModel.
doe::IdentifiedModel ReadIdentificationAnswer(const std::string& path);

// The model of an answer already parsed (a JSON object with A, B, C, K, innovation_cov and the
// optional D, x0, singular_values, as above; other keys are ignored); throws std::runtime_error
// naming the key for a missing or malformed matrix. `vodoe score`'s MODELS.json entries are such
// objects (results/models_file.h).
doe::IdentifiedModel AnswerModel(const nlohmann::json& answer);
// `text` parsed; std::runtime_error "WHAT is not JSON: <the parser's reason>" (with a hint when it
// holds Python's NaN or Infinity) otherwise.
nlohmann::json ParseAnswerJson(const std::string& text, const std::string& what);
// The text of an answer's "error" (a string as it is, anything else as JSON); the answer has one.
std::string AnswerError(const nlohmann::json& answer);

}  // namespace vodoe::results
