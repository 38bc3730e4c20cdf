// `apprentice vision ...`: train, detect, learn-object, bench, make-benchmark, watch, rotation.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include <CLI/CLI.hpp>
#include <opencv2/imgproc.hpp>

#include "host/cli/registry.h"
#include "host/cli/report_output.h"
#include "host/cli/synthetic_sources.h"
#include "common/error.h"
#include "common/files.h"
#include "host/common/report_values.h"
#include "host/vision/alpha_beta_filter.h"
#include "host/vision/camera.h"
#include "host/vision/descriptors.h"
#include "host/vision/detection_benchmark.h"
#include "host/vision/detector.h"
#include "host/vision/image_io.h"
#include "host/vision/object_learning.h"
#include "host/vision/object_model.h"
#include "host/vision/rotation_estimator.h"
#include "host/vision/sift_verifier.h"
#include "host/vision/vision_bench.h"
#include "proto/vision_report.pb.h"
#include "sim/camera/codid_benchmark.h"

namespace apprentice::cli {
namespace {

namespace v = apprentice::vision;
using v::BenchmarkIndex;
using v::BenchmarkTestImage;
using v::DetectVerificationReport;
using v::HypothesisReport;
using v::LearnObjectReport;
using v::RectReport;
using v::RotationReport;
using v::RotationView;
using v::VerificationReport;
using v::VisionBenchReport;
using v::VisionDetectReport;
using v::VisionTrainReport;
using v::VisionWatchReport;
using v::WatchFrame;
namespace sc = apprentice::sim::camera;
using Clock = std::chrono::steady_clock;

RectReport rectReport(const cv::Rect& r, double score) {
  RectReport o;
  o.set_x(r.x);
  o.set_y(r.y);
  o.set_w(r.width);
  o.set_h(r.height);
  o.set_score(score);
  return o;
}

std::string fmt(const char* f, double a) { char b[64]; std::snprintf(b, sizeof b, f, a); return b; }

v::CameraIntrinsics parseIntrinsics(const std::string& s) {
  std::vector<double> x;
  std::stringstream ss(s);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    try { x.push_back(std::stod(tok)); } catch (...) { throw Error("--intrinsics: '" + tok + "' is not a number"); }
  }
  if (x.size() != 4 || !(x[0] > 0) || !(x[1] > 0)) throw Error("--intrinsics must be fx,fy,cx,cy with fx, fy > 0");
  return {x[0], x[1], x[2], x[3]};
}

// --verify (SIFT verification) and --intrinsics (camera intrinsics for the face pose).
void addVerifyOptions(CLI::App* c, bool& verify, std::string& intrinsics, const char* verify_help,
                      const char* intrinsics_help) {
  c->add_flag("--verify", verify, verify_help);
  c->add_option("--intrinsics", intrinsics, intrinsics_help);
}

// SIFT verification around a segmented object enlarged three times (a zoom-in, 6.3.3).
v::Verification verifyAround(const v::LearnedObject& obj, const cv::Mat& img, const cv::Rect& segment) {
  const cv::Rect roi = cv::Rect(segment.x - segment.width, segment.y - segment.height, 3 * segment.width,
                                3 * segment.height) & cv::Rect(cv::Point(), img.size());
  return v::verifySift(obj, img, roi);
}

// The object's planar face pose from a verified homography (5.3.1).
v::PlanarPose facePose(const v::Verification& ver, const v::CameraIntrinsics& K, const v::LearnedObject& obj) {
  return v::poseFromHomography(ver.homography, K, obj.metres_per_pixel,
                               {obj.box.x + obj.box.width / 2.0, obj.box.y + obj.box.height / 2.0});
}

// The vote matrix as a heat map at image scale (hot = likely), blended over the image.
cv::Mat voteHeatMap(const v::VoteMatrix& vm, cv::Size size) {
  cv::Mat norm, up, heat;
  double mx = 0;
  cv::minMaxLoc(vm.votes, nullptr, &mx);
  vm.votes.convertTo(norm, CV_8U, mx > 0 ? 255.0 / mx : 0);
  cv::Mat big(size, CV_8U, cv::Scalar(0));
  for (int r = 0; r < vm.votes.rows; ++r)
    for (int c = 0; c < vm.votes.cols; ++c) {
      // Each vote cell covers the centre stride x stride of its window.
      cv::Rect cell(c * vm.stride_px + (vm.window_px - vm.stride_px) / 2, r * vm.stride_px + (vm.window_px - vm.stride_px) / 2,
                    vm.stride_px, vm.stride_px);
      big(cell & cv::Rect(cv::Point(), size)).setTo(norm.at<uint8_t>(r, c));
    }
  cv::applyColorMap(big, heat, cv::COLORMAP_JET);
  return heat;
}

void addTrain(CLI::App& vision) {
  auto* c = vision.add_subcommand("train", "learn an object's RFCH model from one image (3.5.2)");
  struct Opts { std::string image, mask, background, name, out, spec = "6d"; int clusters = 0, dmax = -1; double mpp = 0; bool json = false; uint64_t seed = 1; };
  auto o = std::make_shared<Opts>();
  c->add_option("--image", o->image, "training image")->required();
  auto* m = c->add_option("--mask", o->mask, "object mask (non-zero = object)");
  c->add_option("--background", o->background, "the same view without the object (6.3.1)")->excludes(m);
  c->add_option("--name", o->name, "object name")->required();
  c->add_option("--out", o->out, "model file (.pb)")->required();
  auto* spec = c->add_option("--descriptors", o->spec,
                              "method name (color-histogram, cch, 4d, 5d-gradient, 5d-laplacian, 6d, 10d, gray) or "
                              "channel list; default 6d, or gray for a grayscale image")
                   ->capture_default_str();
  c->add_option("--clusters", o->clusters, "N cluster centres (default from the descriptors: 80, 130 for 10d)");
  c->add_option("--dmax", o->dmax, "max pixel-pair distance (default 10; 0 for color-histogram)");
  c->add_option("--metres-per-pixel", o->mpp, "object face size per training pixel, for metric pose");
  c->add_option("--seed", o->seed, "K-means seed")->capture_default_str();
  c->add_flag("--json", o->json, "JSON output");
  c->callback([o, spec] {
    if (o->name.empty()) throw Error("--name must not be empty");
    if (o->clusters < 0 || o->clusters > 1000) throw Error("--clusters must be in [1, 1000]");
    if (o->dmax > 64) throw Error("--dmax must be <= 64");
    if (o->mpp < 0) throw Error("--metres-per-pixel must be >= 0");
    cv::Mat img = v::readImage(o->image), mask;
    if (!o->mask.empty()) {
      mask = v::readImage(o->mask);
      if (mask.size() != img.size()) throw Error(o->mask + ": mask size differs from " + o->image);
    } else if (!o->background.empty()) {
      cv::Mat bg = v::readImage(o->background);
      if (bg.size() != img.size() || bg.type() != img.type()) throw Error(o->background + ": differs in size or type from " + o->image);
      mask = v::learnObjectFromDifference(bg, img).mask;
    }
    // A grayscale training image (one channel, or three equal ones) has no colour for the
    // default descriptors: without --descriptors it gets the intensity descriptors.
    std::string spec_text = o->spec;
    if (spec->count() == 0 && v::isGrayscale(img)) {
      spec_text = "gray";
      if (!o->json) std::cerr << o->image << ": a grayscale image, so intensity descriptors (gray)\n";
    }
    v::TrainOptions opt;
    opt.clusters = o->clusters;
    opt.d_max_px = o->dmax;
    opt.seed = o->seed;
    opt.metres_per_pixel = o->mpp;
    auto obj = v::trainObject(img, mask, o->name, v::parseDescriptorSpec(spec_text), opt);
    v::saveObject(o->out, obj);
    VisionTrainReport j;
    j.set_name(obj.name);
    j.set_descriptors(obj.spec.name);
    j.set_dims(static_cast<uint32_t>(obj.scheme.dims()));
    j.set_clusters(static_cast<uint32_t>(obj.scheme.clusters()));
    j.set_d_max_px(static_cast<uint32_t>(obj.d_max_px));
    j.set_sift_features(static_cast<uint32_t>(obj.sift_keypoints.size()));
    *j.mutable_box() = rectReport(obj.box, 0);
    j.set_out(o->out);
    printReport(j, o->json, "trained '" + obj.name + "' (" + obj.spec.name + ", N=" + std::to_string(obj.scheme.clusters()) +
                                      ", d_max=" + std::to_string(obj.d_max_px) + ", " + std::to_string(obj.sift_keypoints.size()) +
                                      " SIFT features) -> " + o->out);
  });
}

void addDetect(CLI::App& vision) {
  auto* c = vision.add_subcommand("detect", "search an image for a learned object (3.3.4)");
  struct Opts { std::string model, image, votes, overlay, intrinsics; bool json = false, verify = false, integral = false; int window = 40, hyps = 5, repeat = 1; double phi = 0.45; };
  auto o = std::make_shared<Opts>();
  c->add_option("--model", o->model, "model file from `vision train`")->required();
  c->add_option("--image", o->image, "image to search")->required();
  c->add_option("--votes", o->votes, "write the vote matrix as a heat map (.png)");
  c->add_option("--overlay", o->overlay, "write the image with the detections drawn (.png)");
  addVerifyOptions(c, o->verify, o->intrinsics, "SIFT verification, homography and corners (6.3.3)",
                   "fx,fy,cx,cy: with --verify and a model with metres-per-pixel, the face pose");
  c->add_flag("--integral", o->integral, "also run the integral-image search with nine subwindows (3.4.3)");
  c->add_option("--window", o->window, "search window side, px (stride = half)")->capture_default_str();
  c->add_option("--hypotheses", o->hyps, "ranked hypotheses to report")->capture_default_str();
  c->add_option("--phi", o->phi, "segmentation threshold Phi")->capture_default_str();
  c->add_option("--repeat", o->repeat,
                "search this many times: time_ms is the first search, warm_ms the median of the others")
      ->capture_default_str();
  c->add_flag("--json", o->json, "JSON output");
  c->callback([o] {
    if (o->window < 8 || o->window % 2 || o->window > 1000) throw Error("--window must be an even number of pixels in [8, 1000]");
    if (o->repeat < 1 || o->repeat > 1000) throw Error("--repeat must be in [1, 1000]");
    const auto t_setup = Clock::now();
    if (o->hyps < 1 || o->hyps > 100) throw Error("--hypotheses must be in [1, 100]");
    if (!(o->phi > 0 && o->phi < 1)) throw Error("--phi must be in (0, 1)");
    auto obj = v::loadObject(o->model);
    cv::Mat img = v::readImage(o->image);
    v::DetectionParams p;
    p.window_px = o->window;
    p.stride_px = o->window / 2;
    p.phi = o->phi;
    p.max_hypotheses = o->hyps;
    v::prepareSearch();
    const double setup_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_setup).count();
    auto t0 = Clock::now();
    auto d = v::detectObject(img, obj, p);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    std::vector<double> warm;
    for (int k = 1; k < o->repeat; ++k) {
      const auto tk = Clock::now();
      v::detectObject(img, obj, p);
      warm.push_back(std::chrono::duration<double, std::milli>(Clock::now() - tk).count());
    }
    VisionDetectReport j;
    const auto& best = d.hypotheses.front();
    j.set_object(obj.name);
    *j.mutable_best() = rectReport(best.window, best.score);
    std::string text = obj.name + ": best window " + std::to_string(best.window.x) + "," + std::to_string(best.window.y) + " " +
                       std::to_string(best.window.width) + "x" + std::to_string(best.window.height) + " vote " + fmt("%.3f", best.score) + "\n";
    for (const auto& h : d.hypotheses) {
      HypothesisReport* hj = j.add_hypotheses();
      *hj->mutable_window() = rectReport(h.window, h.score);
      *hj->mutable_segment() = rectReport(h.segment, h.score);
      text += "  hypothesis " + std::to_string(h.window.x) + "," + std::to_string(h.window.y) + " vote " + fmt("%.3f", h.score) +
              " segment " + std::to_string(h.segment.x) + "," + std::to_string(h.segment.y) + " " + std::to_string(h.segment.width) +
              "x" + std::to_string(h.segment.height) + "\n";
    }
    j.set_vote_matrix_rows(static_cast<uint32_t>(d.vote_matrix.votes.rows));
    j.set_vote_matrix_cols(static_cast<uint32_t>(d.vote_matrix.votes.cols));
    j.set_time_ms(ms);
    j.set_setup_ms(setup_ms);
    text += "  search " + fmt("%.2f", ms) + " ms (set-up: model, image, " + fmt("%.2f", setup_ms) + " ms)\n";
    if (!warm.empty()) {
      std::nth_element(warm.begin(), warm.begin() + warm.size() / 2, warm.end());
      j.mutable_warm_ms()->set_value(warm[warm.size() / 2]);
      text += "  warm search (median of " + std::to_string(warm.size()) + ") " + fmt("%.2f", warm[warm.size() / 2]) + " ms\n";
    }
    if (o->integral) {
      auto h = v::integralImageSearch(d.labels, obj);
      *j.mutable_integral() = rectReport(h.window, h.score);
      text += "  integral-image search: " + std::to_string(h.window.x) + "," + std::to_string(h.window.y) + " " +
              std::to_string(h.window.width) + "x" + std::to_string(h.window.height) + " score " + fmt("%.3f", h.score) + "\n";
    }
    v::Verification ver;
    if (o->verify) {
      ver = verifyAround(obj, img, best.segment);
      DetectVerificationReport* vr = j.mutable_verify();
      VerificationReport* vj = vr->mutable_verification();
      vj->set_recognized(ver.recognized);
      vj->set_matches(static_cast<uint32_t>(ver.matches));
      vj->set_required(static_cast<uint32_t>(ver.required));
      vj->set_training_features(static_cast<uint32_t>(ver.training_features));
      vj->set_inliers(static_cast<uint32_t>(ver.inliers));
      text += std::string("  SIFT: ") + (ver.recognized ? "recognized" : "not recognized") + ", " + std::to_string(ver.matches) +
              " matches (need " + std::to_string(ver.required) + "), " + std::to_string(ver.inliers) + " inliers\n";
      if (ver.has_homography) {
        std::vector<std::vector<double>> cs;
        text += "  corners";
        for (const auto& p : ver.corners) {
          cs.push_back({p.x, p.y});
          text += " (" + fmt("%.1f", p.x) + ", " + fmt("%.1f", p.y) + ")";
        }
        text += "\n";
        *vr->mutable_corners() = report::listValue(report::numberRows(cs));
      } else {
        *vr->mutable_corners() = report::null();
      }
      if (!o->intrinsics.empty()) {
        if (obj.metres_per_pixel <= 0) throw Error(o->model + ": model has no metres_per_pixel (train with --metres-per-pixel) for a pose");
        if (ver.has_homography && ver.recognized) {
          const auto pose = facePose(ver, parseIntrinsics(o->intrinsics), obj);
          const auto& t = pose.t_camera_face_m;
          std::vector<double> r;
          for (int a = 0; a < 3; ++a) for (int b = 0; b < 3; ++b) r.push_back(pose.R_camera_face(a, b));
          auto& pj = *vr->mutable_pose()->mutable_struct_value()->mutable_fields();
          *pj["t_camera_face_m"].mutable_list_value() = report::numberList({t.x(), t.y(), t.z()});
          *pj["R_camera_face"].mutable_list_value() = report::numberList(r);
          text += "  pose: t = (" + fmt("%.3f", t.x()) + ", " + fmt("%.3f", t.y()) + ", " + fmt("%.3f", t.z()) + ") m\n";
        } else {
          *vr->mutable_pose() = report::null();
        }
      }
    } else if (!o->intrinsics.empty()) {
      throw Error("--intrinsics needs --verify");
    }
    if (!o->votes.empty()) v::writeImage(o->votes, voteHeatMap(d.vote_matrix, img.size()));
    if (!o->overlay.empty()) {
      cv::Mat ov;
      if (img.channels() == 1) cv::cvtColor(img, ov, cv::COLOR_GRAY2BGR); else ov = img.clone();
      for (size_t i = d.hypotheses.size(); i-- > 0;)
        cv::rectangle(ov, d.hypotheses[i].segment, i == 0 ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 160, 255), i == 0 ? 2 : 1);
      cv::drawMarker(ov, cv::Point(best.center()), cv::Scalar(0, 0, 255), cv::MARKER_CROSS, 10, 2);
      if (ver.has_homography)
        for (int i = 0; i < 4; ++i) cv::line(ov, ver.corners[i], ver.corners[(i + 1) % 4], cv::Scalar(255, 0, 255), 2);
      v::writeImage(o->overlay, ov);
    }
    printReport(j, o->json, text);
  });
}

void addLearn(CLI::App& vision) {
  auto* c = vision.add_subcommand("learn-object", "segment a demonstrated object by image differencing (6.3.1)");
  struct Opts { std::string bg, scene, out, mask_out; bool json = false; };
  auto o = std::make_shared<Opts>();
  c->add_option("--background", o->bg, "view without the object")->required();
  c->add_option("--scene", o->scene, "the same view with the object")->required();
  c->add_option("--out", o->out, "object image (.png): scene pixels on the mask, black elsewhere")->required();
  c->add_option("--mask-out", o->mask_out, "also write the mask (.png)");
  c->add_flag("--json", o->json, "JSON output");
  c->callback([o] {
    cv::Mat bg = v::readImage(o->bg), sc = v::readImage(o->scene);
    if (bg.size() != sc.size()) throw Error(o->scene + ": size differs from " + o->bg);
    if (bg.type() != sc.type()) throw Error(o->scene + ": pixel type (colour/gray) differs from " + o->bg);
    auto r = v::learnObjectFromDifference(bg, sc);
    v::writeImage(o->out, r.object);
    if (!o->mask_out.empty()) v::writeImage(o->mask_out, r.mask);
    LearnObjectReport j;
    j.set_theta(static_cast<uint32_t>(r.theta));
    j.set_score(r.score);
    j.set_pixels(static_cast<uint32_t>(cv::countNonZero(r.mask)));
    *j.mutable_box() = rectReport(r.box, r.score);
    j.set_out(o->out);
    printReport(j, o->json, "object: threshold " + std::to_string(r.theta) + ", " + std::to_string(cv::countNonZero(r.mask)) +
                                      " px in " + std::to_string(r.box.width) + "x" + std::to_string(r.box.height) + " at " +
                                      std::to_string(r.box.x) + "," + std::to_string(r.box.y) + " -> " + o->out);
  });
}

std::string benchText(const VisionBenchReport& r) {
  std::string text = "vision bench: seed " + std::to_string(r.seed()) + ", " + std::to_string(r.images()) + " images " +
                     std::to_string(r.width()) + "x" + std::to_string(r.height()) + ", 10 objects + 4 distractors\n" +
                     "histogram methods: window " + std::to_string(r.window_px()) + " px, stride " +
                     std::to_string(r.window_px() / 2) + " px; times are thread CPU ms\n" +
                     "method            same    changed  ms/image  ms/search\n";
  for (const auto& row : r.rows()) {
    char line[160];
    std::snprintf(line, sizeof line, "%-16s %6.1f%%  %6.1f%%  %8.2f  %9.2f\n", row.method().c_str(),
                  100 * row.same_lighting(), 100 * row.changed_lighting(), row.ms_per_image(), row.ms_per_search());
    text += line;
  }
  for (const auto& sp : r.speed())
    text += "one search of a " + std::to_string(r.width()) + "x" + std::to_string(r.height()) + " image, " + sp.config() +
            ": " + fmt("%.2f", sp.rfch_ms()) + " ms (" + sp.simd() + "; descriptors " + fmt("%.2f", sp.descriptors_ms()) +
            ", with quantization " + fmt("%.2f", sp.quantize_ms()) + ", pair counts + votes " + fmt("%.2f", sp.votes_ms()) +
            " ms); baseline matchTemplate " + fmt("%.2f", sp.baseline_match_template_ms()) + " ms; ratio " +
            fmt("%.2f", sp.ratio_to_baseline()) + "\n";
  return text;
}

void addBench(CLI::App& vision) {
  auto* c = vision.add_subcommand("bench", "Table 3.1 on a generated CODID-like benchmark");
  struct Opts { v::VisionBenchOptions bench; bool json = false; std::string textures = kCodidTextures; };
  auto o = std::make_shared<Opts>();
  c->add_option("--seed", o->bench.seed, "benchmark seed (arrangements, poses, noise)")->capture_default_str();
  c->add_option("--simd", o->bench.simd,
                "vector width of the search kernels: auto (the widest this CPU runs), sse2, avx2 or avx512 (same results)")
      ->capture_default_str();
  c->add_option("--arrangements", o->bench.arrangements, "arrangements (two images each)")->capture_default_str();
  c->add_option("--methods", o->bench.methods, "subset of methods")->delimiter(',');
  c->add_option("--textures", o->textures, "folder of OpenCV sample photographs")->capture_default_str();
  c->add_option("--speed-reps", o->bench.speed_repetitions, "repetitions of the speed measurement")->capture_default_str();
  c->add_option("--window", o->bench.window_px, "search window side of the histogram methods, px (stride = half)")
      ->capture_default_str();
  c->add_flag("--json", o->json, "JSON output");
  c->callback([o] {
    const VisionBenchReport r = v::runVisionBenchmark(o->bench, codidSource(o->textures));
    printReport(r, o->json, benchText(r));
  });
}

void addMakeBenchmark(CLI::App& vision) {
  auto* c = vision.add_subcommand("make-benchmark", "write a generated CODID-like benchmark to a folder");
  struct Opts { uint64_t seed = 1; int arrangements = 20; std::string out, textures = kCodidTextures; };
  auto o = std::make_shared<Opts>();
  c->add_option("--out", o->out, "output folder")->required();
  c->add_option("--seed", o->seed, "seed")->capture_default_str();
  c->add_option("--arrangements", o->arrangements, "arrangements")->capture_default_str();
  c->add_option("--textures", o->textures, "folder of OpenCV sample photographs")->capture_default_str();
  c->callback([o] {
    if (o->arrangements < 1 || o->arrangements > 500) throw Error("--arrangements must be in [1, 500]");
    const sc::CodidBenchmark b = codidBenchmark(o->seed, o->arrangements, o->textures);
    std::error_code ec;
    std::filesystem::create_directories(o->out, ec);
    if (ec) throw Error(o->out + ": cannot create folder (" + ec.message() + ")");
    BenchmarkIndex index;
    for (const auto& t : b.training) {
      v::writeImage(o->out + "/train_" + t.name + ".png", t.bgr);
      v::writeImage(o->out + "/train_" + t.name + "_mask.png", t.mask);
      index.add_training(t.name);
    }
    for (const auto& t : b.tests) {
      const std::string f = "test_" + std::to_string(t.arrangement) + "_" + std::to_string(t.lighting) + ".png";
      v::writeImage(o->out + "/" + f, t.bgr);
      BenchmarkTestImage* tj = index.add_tests();
      tj->set_image(f);
      tj->set_lighting(static_cast<uint32_t>(t.lighting));
      for (const auto& lb : t.targets) (*tj->mutable_boxes())[lb.name] = rectReport(lb.box, lb.visible_px);
    }
    writeFileAtomic(o->out + "/benchmark.json", reportJson(index));
    printText("wrote " + std::to_string(b.training.size()) + " training and " + std::to_string(b.tests.size()) +
              " test images to " + o->out + " (boxes in benchmark.json; score = visible pixels)");
  });
}


// Frames from a camera: detect, optionally verify and take the face pose, and track it with
// the alpha-beta filter (3.6.1.1). Without a pose the filter tracks the best hypothesis's
// image centre (X, Y in pixels, the other four components zero).
void addWatch(CLI::App& vision) {
  auto* c = vision.add_subcommand("watch", "detect and track an object over camera frames (3.6.1.1)");
  struct Opts { std::string model, camera, intrinsics; int frames = 0; bool verify = false, json = false; double alpha = 0.5, beta = 0.2, fps = 30; };
  auto o = std::make_shared<Opts>();
  c->add_option("--model", o->model, "model file from `vision train`")->required();
  c->add_option("--camera", o->camera, "device index, video file, image pattern or image folder")->required();
  c->add_option("--frames", o->frames, "stop after this many frames (0 = end of stream)")->capture_default_str();
  addVerifyOptions(c, o->verify, o->intrinsics, "SIFT verification per frame",
                   "fx,fy,cx,cy: track the metric face pose (needs --verify)");
  c->add_option("--alpha", o->alpha, "filter gain alpha")->capture_default_str();
  c->add_option("--beta", o->beta, "filter gain beta")->capture_default_str();
  c->add_option("--fps", o->fps, "frame rate, 1/dT")->capture_default_str();
  c->add_flag("--json", o->json, "JSON output");
  c->callback([o] {
    if (o->frames < 0) throw Error("--frames must be >= 0");
    if (!(o->fps > 0) || o->fps > 10000) throw Error("--fps must be in (0, 10000]");
    if (!o->intrinsics.empty() && !o->verify) throw Error("--intrinsics needs --verify");
    auto obj = v::loadObject(o->model);
    v::CameraIntrinsics K;
    if (!o->intrinsics.empty()) {
      K = parseIntrinsics(o->intrinsics);
      if (obj.metres_per_pixel <= 0) throw Error(o->model + ": model has no metres_per_pixel (train with --metres-per-pixel) for a pose");
    }
    v::AlphaBetaFilter filter(o->alpha, o->beta, 1.0 / o->fps);
    auto cam = v::openCamera(o->camera);
    VisionWatchReport j;
    j.set_camera(cam->describe());
    j.set_units(o->intrinsics.empty() ? "pixels" : "metres, radians");
    std::string text;
    cv::Mat frame;
    for (int k = 0; (o->frames == 0 || k < o->frames) && cam->grab(frame); ++k) {
      auto d = v::detectObject(frame, obj);
      const auto& best = d.hypotheses.front();
      WatchFrame& fj = *j.add_frames();
      fj.set_frame(static_cast<uint32_t>(k));
      *fj.mutable_best() = rectReport(best.window, best.score);
      v::AlphaBetaFilter::Pose z = v::AlphaBetaFilter::Pose::Zero();
      z[0] = best.center().x;
      z[1] = best.center().y;
      bool metric = false;
      if (o->verify) {
        const v::Verification ver = verifyAround(obj, frame, best.segment);
        fj.set_recognized(ver.recognized);
        if (!o->intrinsics.empty() && ver.recognized) {
          const auto pose = facePose(ver, K, obj);
          const auto& R = pose.R_camera_face;
          z << pose.t_camera_face_m.x(), pose.t_camera_face_m.y(), pose.t_camera_face_m.z(),
              std::atan2(R(2, 1), R(2, 2)), -std::asin(std::clamp(R(2, 0), -1.0, 1.0)), std::atan2(R(1, 0), R(0, 0));
          metric = true;
        }
      }
      // Without a metric pose in a metric track, the frame is only predicted.
      if (!o->intrinsics.empty() && !metric) {
        if (filter.initialized()) filter.predict();
      } else {
        filter.update(z);
      }
      *fj.mutable_measurement() = metric || o->intrinsics.empty()
                                      ? report::listValue(report::numberList({z.data(), z.data() + 6}))
                                      : report::null();
      const auto f = filter.pose();
      *fj.mutable_filtered() = filter.initialized() ? report::listValue(report::numberList({f.data(), f.data() + 6}))
                                                    : report::null();
      text += "frame " + std::to_string(k) + ": best " + std::to_string(best.window.x) + "," + std::to_string(best.window.y) + " vote " +
              fmt("%.3f", best.score) + (filter.initialized() ? ", filtered (" + fmt("%.3f", f[0]) + ", " + fmt("%.3f", f[1]) + ", " + fmt("%.3f", f[2]) + ")" : std::string()) + "\n";
    }
    printReport(j, o->json, text.empty() ? "no frames" : text);
  });
}

// Rotation about the vertical axis from labelled training views (3.6). No model file: the
// views are learned on each call (one shared cluster scheme, a few hundred ms).
void addRotation(CLI::App& vision) {
  auto* c = vision.add_subcommand("rotation", "estimate an object's rotation from labelled training views (3.6)");
  struct Opts { std::vector<std::string> views; std::string image, mask, spec = "6d"; int clusters = 50, dmax = 10; double sigma = 5, step = 1; uint64_t seed = 1; bool json = false; };
  auto o = std::make_shared<Opts>();
  c->add_option("--view", o->views, "training view IMG@DEG (the whole image is the object), at least two")->required();
  c->add_option("--image", o->image, "segmented object whose rotation is wanted")->required();
  c->add_option("--mask", o->mask, "object mask of --image (non-zero = object)");
  c->add_option("--descriptors", o->spec, "method name or channel list, as for train")->capture_default_str();
  c->add_option("--clusters", o->clusters, "N cluster centres (3.6.3: 50)")->capture_default_str();
  c->add_option("--dmax", o->dmax, "max pixel-pair distance")->capture_default_str();
  c->add_option("--sigma", o->sigma, "Gaussian width of eq. 3.5, degrees (0 = winner takes all)")->capture_default_str();
  c->add_option("--step", o->step, "resolution of P(beta), degrees")->capture_default_str();
  c->add_option("--seed", o->seed, "K-means seed")->capture_default_str();
  c->add_flag("--json", o->json, "JSON output");
  c->callback([o] {
    if (o->views.size() < 2) throw Error("--view: at least two training views needed");
    if (o->clusters < 1 || o->clusters > 1000) throw Error("--clusters must be in [1, 1000]");
    if (o->dmax < 1 || o->dmax > 64) throw Error("--dmax must be in [1, 64]");
    if (!(o->sigma >= 0) || o->sigma > 180) throw Error("--sigma must be in [0, 180] degrees");
    if (!(o->step > 0) || o->step > 90) throw Error("--step must be in (0, 90] degrees");
    std::vector<v::LabelledView> views;
    for (const auto& arg : o->views) {
      const auto at = arg.rfind('@');
      if (at == std::string::npos || at == 0 || at + 1 == arg.size())
        throw Error("--view '" + arg + "' must be IMG@DEG, e.g. view_030.png@30");
      const std::string angle = arg.substr(at + 1);
      double deg = 0;
      try {
        size_t used = 0;
        deg = std::stod(angle, &used);
        if (used != angle.size()) throw std::invalid_argument("trailing");
      } catch (const std::exception&) {
        throw Error("--view '" + arg + "': angle '" + angle + "' is not a number");
      }
      if (!std::isfinite(deg) || std::abs(deg) > 360) throw Error("--view '" + arg + "': angle must be in [-360, 360] degrees");
      views.push_back({v::readImage(arg.substr(0, at)), cv::Mat(), deg});
    }
    cv::Mat img = v::readImage(o->image), mask;
    if (!o->mask.empty()) {
      mask = v::readImage(o->mask);
      if (mask.size() != img.size()) throw Error(o->mask + ": mask size differs from " + o->image);
      if (mask.channels() != 1) cv::cvtColor(mask, mask, mask.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
      mask = mask > 0;
      if (cv::countNonZero(mask) == 0) throw Error(o->mask + ": mask is empty");
    }
    v::RotationParams p;
    p.clusters = o->clusters;
    p.d_max_px = o->dmax;
    p.sigma_deg = o->sigma;
    p.step_deg = o->step;
    p.seed = o->seed;
    const auto t0 = Clock::now();
    const auto est = v::RotationEstimator::train(views, v::parseDescriptorSpec(o->spec), p);
    const auto t1 = Clock::now();
    const auto e = est.estimate(img, mask);
    const auto t2 = Clock::now();
    RotationReport j;
    j.set_angle_deg(e.angle_deg);
    // Eq. 3.10 is unbounded when the second-best view matches no better than the average.
    report::setFinite(j, &RotationReport::mutable_confidence, e.confidence);
    for (size_t i = 0; i < views.size(); ++i) {
      RotationView* vj = j.add_views();
      vj->set_angle_deg(views[i].angle_deg);
      vj->set_match(e.match[i]);
    }
    j.set_train_ms(std::chrono::duration<double, std::milli>(t1 - t0).count());
    j.set_time_ms(std::chrono::duration<double, std::milli>(t2 - t1).count());
    printReport(j, o->json,
         "rotation " + fmt("%.1f", e.angle_deg) + " deg, confidence " +
             (std::isfinite(e.confidence) ? fmt("%.2f", e.confidence) : std::string("unbounded")) + " (eq. 3.10), from " +
             std::to_string(views.size()) + " views");
  });
}

static CommandRegistrar reg([](CLI::App& root) {
  auto* vision = root.add_subcommand("vision", "object detection, verification and pose (thesis ch. 3, 6.3)");
  vision->require_subcommand(1);
  addTrain(*vision);
  addDetect(*vision);
  addLearn(*vision);
  addBench(*vision);
  addMakeBenchmark(*vision);
  addWatch(*vision);
  addRotation(*vision);
});

}  // namespace
}  // namespace apprentice::cli
