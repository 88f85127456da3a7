// The entry points of the `vodoe` subcommands, one per cli/<name>_command.cc.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace vodoe::cli {

int RunDesignCommand(const std::vector<std::string>& args, std::ostream& out);
int RunSimulateCommand(const std::vector<std::string>& args, std::ostream& out);
int RunAnovaCommand(const std::vector<std::string>& args, std::ostream& out);
int RunRegressCommand(const std::vector<std::string>& args, std::ostream& out);
int RunAllanCommand(const std::vector<std::string>& args, std::ostream& out);
int RunIdentCommand(const std::vector<std::string>& args, std::ostream& out);
int RunMergeCommand(const std::vector<std::string>& args, std::ostream& out);
int RunRunCommand(const std::vector<std::string>& args, std::ostream& out);
int RunReportCommand(const std::vector<std::string>& args, std::ostream& out);
int RunAnalyzeCommand(const std::vector<std::string>& args, std::ostream& out);
int RunPowerCommand(const std::vector<std::string>& args, std::ostream& out);
int RunFitCommand(const std::vector<std::string>& args, std::ostream& out);
int RunCheckCommand(const std::vector<std::string>& args, std::ostream& out);
int RunSweepCommand(const std::vector<std::string>& args, std::ostream& out);
int RunPlanCommand(const std::vector<std::string>& args, std::ostream& out);
int RunExportCommand(const std::vector<std::string>& args, std::ostream& out);
int RunScoreCommand(const std::vector<std::string>& args, std::ostream& out);
int RunCompareCommand(const std::vector<std::string>& args, std::ostream& out);

}  // namespace vodoe::cli
