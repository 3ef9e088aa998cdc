#include "framework/cli/command_line.hpp"

#include "framework/plugin.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>

#include "framework/cli/exit_codes.hpp"

namespace piezosim::cli {

namespace {
/// CLI11's help with the usage line first ("usage: piezosim modal [OPTIONS] FILE", as the
/// top-level usage and every Unix tool print it), then the description, options and footer.
class UsageFirstFormatter : public CLI::Formatter {
 public:
  UsageFirstFormatter() { label("Usage", "usage"); }
  std::string make_help(const CLI::App* app, std::string name,
                        CLI::AppFormatMode mode) const override {
    if (mode == CLI::AppFormatMode::Sub) return make_expanded(app);
    std::string text = make_usage(app, std::move(name));
    const std::string description = make_description(app);
    if (!description.empty()) text += "\n" + description;
    text += make_positionals(app);
    text += make_groups(app, mode);
    text += make_subcommands(app, mode);
    text += "\n" + make_footer(app);
    return text;
  }
};
}  // namespace

std::unique_ptr<CLI::App> make_command(const std::string& command, const std::string& description) {
  auto app = std::make_unique<CLI::App>(description, "piezosim " + command);
  app->formatter(std::make_shared<UsageFirstFormatter>());
  app->footer("exit status: 0 ok, 2 user error, 3 run failure, 130 interrupted");
  return app;
}

std::optional<int> parse_command_line(CLI::App& app, const std::vector<std::string>& args) {
  // CLI11 consumes a vector from its back.
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    return usage_error(app, e.what());
  }
  return std::nullopt;
}

CLI::Option* add_set_option(CLI::App& app, std::vector<std::string>& overrides) {
  return app
      .add_option("--set", overrides,
                  "override a parameter, block.param=value (repeatable; subsystem blocks by "
                  "their dotted name)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
}

CLI::Option* add_plugin_option(CLI::App& app, std::vector<std::string>& plugins) {
  // Set while parsing, so that it holds before any --plugin or a scenario's plugins load.
  app.add_flag_callback(
      "--no-plugins", [] { set_plugins_allowed(false); },
      "refuse every plugin (--plugin or the scenario's plugins list): they are native code "
      "that runs with your rights");
  return app.add_option("--plugin", plugins, "load the block types of this plugin (repeatable)")
      ->allow_extra_args(false)
      ->type_name("LIB.so");
}

CLI::Validator positive_finite() {
  return {[](const std::string& text) -> std::string {
            double v = 0;
            if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v) || !(v > 0)) {
              return "expected a finite number > 0, got '" + text + "'";
            }
            return {};
          },
          "POSITIVE"};
}

int usage_error(const CLI::App& app, const std::string& what) {
  std::cerr << app.get_name() << ": error: " << what << "\n  hint: " << app.get_name()
            << " --help shows the usage\n";
  return kExitUser;
}

}  // namespace piezosim::cli
