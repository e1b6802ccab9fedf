// `dafctl features`: the DAF's sound features of a WAV file as .npy arrays.
#include "command_family.hpp"

#include <iostream>
#include <thread>

#include "daf/audio/features.hpp"
#include "daf/runtime/errors.hpp"

namespace daf::dafctl {
namespace {

struct FeatureArgs {
  std::string in, stft, psd;
};

int run_features(const FeatureArgs& a) {
  if (a.stft.empty() && a.psd.empty()) throw config::ConfigError("features: give --stft and/or --psd");
  try {
    const auto audio = audio::read_wav(a.in);
    const auto f = audio::compute_features(audio, static_cast<int>(std::thread::hardware_concurrency()));
    if (!a.stft.empty()) io::write_npy(a.stft, f.stft);
    if (!a.psd.empty()) io::write_npy(a.psd, f.psd);
    std::cout << a.in << ": " << audio.channels << " x " << audio.frames() << " samples at " << audio.sample_rate
              << " Hz -> |STFT| " << f.stft.shape[0] << " x " << f.stft.shape[1] << " x " << f.stft.shape[2]
              << ", PSD " << f.psd.shape[0] << " x " << f.psd.shape[1] << "\n";
  } catch (const io::IoError& e) {  // audio::AudioError too
    throw config::ConfigError(e.what());
  }
  return 0;
}

struct AudioCommands final : CommandFamily {
  FeatureArgs a;
  void add(CLI::App& app, std::function<int()>& action) override {
    auto* cmd = app.add_subcommand("features", "Write the |STFT| and Welch PSD of a WAV file as float32 .npy (scipy's conventions)");
    cmd->add_option("in", a.in, "WAV file: 16-bit PCM or 32-bit float, any channels")->required();
    cmd->add_option("--stft", a.stft, "|STFT| .npy: channels x 257 x frames (Hann 512, hop 128)");
    cmd->add_option("--psd", a.psd, "Welch PSD .npy: channels x 129 (Hann 256, overlap 128, density)");
    cmd->callback([this, &action] { action = [this] { return run_features(a); }; });
  }
};

}  // namespace

DAFCTL_COMMAND_FAMILY(AudioCommands, 60)

}  // namespace daf::dafctl
