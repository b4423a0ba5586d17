#include "commands.h"

namespace vbi::cli {

const std::vector<CommandEntry>& all_commands() {
  static const std::vector<CommandEntry> commands = {
      {"run", add_run_command},           {"modal", add_modal_command},
      {"validate", add_validate_command}, {"report", add_report_command},
      {"export", add_export_command},     {"compare", add_compare_command},
      {"merge", add_merge_command},
  };
  return commands;
}

}  // namespace vbi::cli
