#pragma once
// A family of dafctl's commands (sim, model, vision, ...). Each family's
// file defines one and registers it with DAFCTL_COMMAND_FAMILY; dafctl's
// main makes every registered family and lets it add its subcommands. The
// values a family's options bind are its members, not function-local
// statics: each app made gets its own.
#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <vector>

namespace daf::dafctl {

class CommandFamily {
 public:
  virtual ~CommandFamily() = default;
  // Adds the family's subcommands to `app`; the one chosen stores its run in `action`.
  virtual void add(CLI::App& app, std::function<int()>& action) = 0;
};

using FamilyMaker = std::unique_ptr<CommandFamily> (*)();
// Called by DAFCTL_COMMAND_FAMILY at start-up; `order` is the family's
// place in dafctl's help (and after the families it adds to).
bool register_command_family(int order, FamilyMaker make);
// One of every registered family, in their order.
std::vector<std::unique_ptr<CommandFamily>> make_command_families();

}  // namespace daf::dafctl

// In a family's .cpp, at namespace scope. The family's library is an
// object library, so that the linker keeps this registration.
#define DAFCTL_COMMAND_FAMILY(Type, order)                                                                          \
  namespace {                                                                                                        \
  [[maybe_unused]] const bool registered_##Type =                                                                     \
      ::daf::dafctl::register_command_family(order, [] { return std::unique_ptr<::daf::dafctl::CommandFamily>(new Type); }); \
  }
