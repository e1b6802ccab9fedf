#include "security_commands.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include "command_family.hpp"
#include "daf/runtime/errors.hpp"
#include "launch_file.hpp"

extern char** environ;

namespace daf::dafctl {

namespace fs = std::filesystem;
using config::ConfigError;

namespace {

// Runs openssl with `args`; its output goes to `log`, shown when it fails.
void openssl(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv{"openssl"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> c;
  for (auto& a : argv) c.push_back(a.data());
  c.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&files, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, "openssl", &files, nullptr, c.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (err != 0) throw ConfigError("security: cannot run openssl (install the openssl package)");
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    std::string cmd;
    for (const auto& a : argv) cmd += " " + a;
    throw ConfigError("security: openssl failed:" + cmd + "\n" + text.str());
  }
}

void write_file(const fs::path& file, const std::string& text, bool secret = false) {
  std::ofstream(file) << text;
  if (secret) fs::permissions(file, fs::perms::owner_read | fs::perms::owner_write);
}

std::string utc(std::time_t t) {
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", std::gmtime(&t));
  return buf;
}

bool valid_identity(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (const char ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '-') return false;
  return true;
}

// Signs `xml` with the CA as S/MIME, as Fast DDS's Access-Permissions plugin reads it.
void sign(const fs::path& dir, const fs::path& xml, const fs::path& out) {
  openssl({"smime", "-sign", "-text", "-in", xml.string(), "-out", out.string(), "-signer", (dir / "ca" / "ca.pem").string(),
           "-inkey", (dir / "ca" / "ca.key").string()},
          dir / "ca" / "openssl.log");
}

void make_ca(const fs::path& dir, int days) {
  const auto ca = dir / "ca";
  fs::create_directories(ca);
  openssl({"ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", (ca / "ca.key").string()}, ca / "openssl.log");
  fs::permissions(ca / "ca.key", fs::perms::owner_read | fs::perms::owner_write);
  openssl({"req", "-new", "-x509", "-sha256", "-days", std::to_string(days), "-key", (ca / "ca.key").string(), "-out",
           (ca / "ca.pem").string(), "-subj", "/CN=DAF stack CA", "-addext", "basicConstraints=critical,CA:TRUE",
           "-addext", "keyUsage=critical,digitalSignature,keyCertSign,cRLSign"},
          ca / "openssl.log");
  write_file(dir / "governance.xml", governance_xml());
  sign(dir, dir / "governance.xml", dir / "governance.p7s");
}

void make_identity(const fs::path& dir, const std::string& name, int days) {
  const auto id = dir / "identities" / name;
  fs::create_directories(id);
  const auto log = id / "openssl.log";
  openssl({"ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", (id / "key.pem").string()}, log);
  fs::permissions(id / "key.pem", fs::perms::owner_read | fs::perms::owner_write);
  openssl({"req", "-new", "-sha256", "-key", (id / "key.pem").string(), "-out", (id / "cert.csr").string(), "-subj", "/CN=" + name},
          log);
  openssl({"x509", "-req", "-sha256", "-days", std::to_string(days), "-in", (id / "cert.csr").string(), "-CA",
           (dir / "ca" / "ca.pem").string(), "-CAkey", (dir / "ca" / "ca.key").string(), "-CAcreateserial", "-CAserial",
           (dir / "ca" / "ca.srl").string(), "-out", (id / "cert.pem").string()},
          log);
  fs::remove(id / "cert.csr");
  const std::time_t now = std::time(nullptr);
  write_file(id / "permissions.xml", permissions_xml(name, utc(now - 3600), utc(now + std::time_t{days} * 86400)));
  sign(dir, id / "permissions.xml", id / "permissions.p7s");
}

}  // namespace

std::string governance_xml() {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- Written by dafctl security init: every domain of the stack, members only,
     discovery, liveliness, metadata and data encrypted (AES-GCM). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
}

std::string permissions_xml(const std::string& identity, const std::string& not_before, const std::string& not_after) {
  std::ostringstream x;
  x << R"(<?xml version="1.0" encoding="UTF-8"?>
<!-- Written by dafctl security init: what )"
    << identity << R"( may do. -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name=")"
    << identity << R"(">
      <subject_name>CN=)"
    << identity << R"(</subject_name>
      <validity>
        <not_before>)"
    << not_before << R"(</not_before>
        <not_after>)"
    << not_after << R"(</not_after>
      </validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        <publish><topics><topic>*</topic></topics></publish>
        <subscribe><topics><topic>*</topic></topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)";
  return x.str();
}

int security_init(const SecurityInitOptions& o, std::ostream& out) {
  if (o.dir.empty()) throw ConfigError("security init: no directory given");
  if (o.days < 1) throw ConfigError("security init: --days must be at least 1");
  std::set<std::string> names(o.identities.begin(), o.identities.end());
  for (const auto& file : o.launch_files)
    for (const auto& c : launch::load_launch_file(file, {launch::executable_dir()}).components) names.insert(c.name);
  if (names.empty()) throw ConfigError("security init: no identities (give --identity NAME or --launch FILE)");
  for (const auto& n : names)
    if (!valid_identity(n)) throw ConfigError("security init: identity '" + n + "' is not 1..64 letters, digits, '_' or '-'");
  const fs::path dir = fs::absolute(o.dir);
  const bool has_ca = fs::exists(dir / "ca" / "ca.pem");
  if (!has_ca) {
    make_ca(dir, o.days);
    out << "security: created the CA and the governance in " << dir.string() << "\n";
  }
  for (const auto& n : names) {
    if (fs::exists(dir / "identities" / n / "cert.pem")) {
      out << "security: " << n << " already has an identity; kept\n";
      continue;
    }
    make_identity(dir, n, o.days);
    out << "security: identity " << n << " (CN=" << n << ")\n";
  }
  out << "run the stack with: dafctl --security " << dir.string() << " launch FILE\n";
  return 0;
}

namespace {

struct SecurityCommands final : CommandFamily {
  SecurityInitOptions o;
  void add(CLI::App& app, std::function<int()>& action) override {
    auto* security = app.add_subcommand("security", "DDS-Security: certificates and signed policies");
    security->require_subcommand(1);
    auto* init = security->add_subcommand("init", "Create a CA, an identity per component and the signed governance and permissions");
    init->add_option("dir", o.dir, "directory to create (or to add identities to)")->required();
    init->add_option("--identity", o.identities, "an identity name (repeatable)");
    init->add_option("--launch", o.launch_files, "every component of this launch file gets an identity (repeatable)");
    init->add_option("--days", o.days, "validity of certificates and grants")->capture_default_str();
    init->footer(
        "With neither --identity nor --launch: the components of every file in config/launch, and 'dafctl'.\n"
        "Then: dafctl --security DIR launch FILE (each component uses the identity of its name).");
    init->callback([this, &action] {
      action = [this] {
        if (o.identities.empty() && o.launch_files.empty()) {
          for (const auto& e : fs::directory_iterator(std::string(DAF_SOURCE_DIR) + "/config/launch"))
            if (e.path().extension() == ".yaml") o.launch_files.push_back(e.path().string());
          o.identities.push_back("dafctl");
        }
        return security_init(o, std::cout);
      };
    });
  }
};

}  // namespace

DAFCTL_COMMAND_FAMILY(SecurityCommands, 40)

}  // namespace daf::dafctl
