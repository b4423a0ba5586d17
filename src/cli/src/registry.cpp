#include "commands.h"

namespace vbi::cli {

const std::vector<AddCommand>& all_commands() {
  static const std::vector<AddCommand> commands = {
      add_run_command,
      add_modal_command,
      add_validate_command,
      add_report_command,
      add_export_command,
      add_compare_command,
      add_merge_command,
  };
  return commands;
}

}  // namespace vbi::cli
