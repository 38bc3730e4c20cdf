// Emulated grasps as glove recording files (proto/grasp.proto), the format the host reads.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "proto/grasp.pb.h"
#include "sim/human_hand/human_hand.h"

namespace apprentice::sim {

/// A performed grasp as a labelled GloveRecording of `user`.
grasp::GloveRecording toRecording(const GraspTrial& trial, const std::string& user);

/// Seed of trial n of grasp type g (index in emulatedGraspNames()) for any user: trials are
/// reproducible one by one, whatever else is synthesized.
uint64_t trialSeed(int grasp_index, int n);

/// Trials first .. first + count - 1 of every listed grasp by the user of user_seed, grasp by
/// grasp. Throws std::invalid_argument for an unknown grasp name.
std::vector<grasp::GloveRecording> synthesizeRecordings(uint64_t user_seed,
                                                        const std::vector<std::string>& grasps,
                                                        int first, int count,
                                                        const GloveNoise& noise = GloveNoise{});

/// As synthesizeRecordings, by the styled user of user_seed under the style configuration
/// (HumanUser::fromSeed(user_seed, styles)). Throws std::invalid_argument for an unknown grasp
/// name or an invalid configuration.
std::vector<grasp::GloveRecording> synthesizeStyledRecordings(uint64_t user_seed, const StyleConfig& styles,
                                                              const std::vector<std::string>& grasps,
                                                              int first, int count,
                                                              const GloveNoise& noise = GloveNoise{});

}  // namespace apprentice::sim
