#include "perception/color_model.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <opencv2/ml.hpp>

#include "core/error.h"

namespace interceptor::perception {

namespace {

constexpr double kHueRange = 180.0;   // OpenCV 8-bit hue
constexpr double kHueCentre = 90.0;   // where the rotation puts a mixture's mean hue
constexpr double kMinVariance = 4.0;  // [units^2] floor on each covariance's diagonal
constexpr double kLog2Pi = 1.8378770664093453;

double WrapHue(double h) {
  h = std::fmod(h, kHueRange);
  return h < 0 ? h + kHueRange : h;
}

}  // namespace

double CircularMeanHue(const cv::Mat& hsv) {
  cv::Mat samples;
  hsv.convertTo(samples, CV_64F);
  double c = 0, s = 0;
  for (int i = 0; i < samples.rows; ++i) {
    const double a = samples.at<double>(i, 0) * 2 * std::numbers::pi / kHueRange;
    c += std::cos(a);
    s += std::sin(a);
  }
  return WrapHue(std::atan2(s, c) * kHueRange / (2 * std::numbers::pi));
}

bool HsvMixture::Fit(const cv::Mat& hsv_samples, int k) {
  if (hsv_samples.rows < 3 * k || hsv_samples.cols != 3) return false;
  hue_shift = static_cast<int>(std::lround(WrapHue(kHueCentre - CircularMeanHue(hsv_samples))));
  cv::Mat x;
  hsv_samples.convertTo(x, CV_64F);
  for (int i = 0; i < x.rows; ++i) x.at<double>(i, 0) = WrapHue(x.at<double>(i, 0) + hue_shift);
  cv::Ptr<cv::ml::EM> em = cv::ml::EM::create();
  em->setClustersNumber(k);
  em->setCovarianceMatrixType(cv::ml::EM::COV_MAT_GENERIC);
  em->setTermCriteria(cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-4));
  if (!em->trainEM(x)) return false;
  const cv::Mat w = em->getWeights(), mu = em->getMeans();
  std::vector<cv::Mat> covs;
  em->getCovs(covs);
  weights.clear(), means.clear(), inv_covs.clear(), log_norms.clear();
  for (int j = 0; j < k; ++j) {
    cv::Matx33d cov;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) cov(r, c) = covs[static_cast<size_t>(j)].at<double>(r, c);
    for (int r = 0; r < 3; ++r) cov(r, r) = std::max(cov(r, r), kMinVariance);
    const double det = cv::determinant(cov);
    if (!(det > 0) || !std::isfinite(det)) return false;
    const double wj = w.at<double>(0, j);
    if (!(wj > 0)) continue;
    weights.push_back(wj);
    means.emplace_back(mu.at<double>(j, 0), mu.at<double>(j, 1), mu.at<double>(j, 2));
    inv_covs.push_back(cov.inv());
    log_norms.push_back(std::log(wj) - 0.5 * (3 * kLog2Pi + std::log(det)));
  }
  return !weights.empty();
}

double HsvMixture::LogLikelihood(const cv::Vec3d& hsv) const {
  const cv::Vec3d x(WrapHue(hsv[0] + hue_shift), hsv[1], hsv[2]);
  // log-sum-exp over the components; each is also evaluated one hue period away on the side
  // nearer to it, so that a component near the wrap sees both ends of the hue circle.
  double best = -1e300;
  std::vector<double> terms;
  terms.reserve(means.size());
  for (size_t j = 0; j < means.size(); ++j) {
    cv::Vec3d d = x - means[j];
    if (d[0] > kHueRange / 2) d[0] -= kHueRange;
    if (d[0] < -kHueRange / 2) d[0] += kHueRange;
    const double m = d.dot(inv_covs[j] * d);
    terms.push_back(log_norms[j] - 0.5 * m);
    best = std::max(best, terms.back());
  }
  double sum = 0;
  for (double t : terms) sum += std::exp(t - best);
  return best + std::log(sum);
}

ColorModel ColorModel::Train(const cv::Mat& target_hsv, const cv::Mat& background_hsv, const ColorModelOptions& o,
                             const std::string& name) {
  ColorModel m;
  m.name_ = name;
  m.log_prior_ = o.log_prior;
  if (!m.target_.Fit(target_hsv, o.target_components))
    throw std::runtime_error("colour model: EM failed on the " + std::to_string(target_hsv.rows) + " target pixels");
  if (!m.background_.Fit(background_hsv, o.background_components))
    throw std::runtime_error("colour model: EM failed on the " + std::to_string(background_hsv.rows) +
                             " background pixels");
  m.BuildTable();
  return m;
}

double ColorModel::LogRatio(const cv::Vec3d& hsv) const {
  return target_.LogLikelihood(hsv) + log_prior_ - background_.LogLikelihood(hsv);
}

void ColorModel::BuildTable() {
  lut_ = BgrLut::FromHsvRule([this](const cv::Vec3b& h) { return LogRatio(cv::Vec3d(h[0], h[1], h[2])) > 0; });
}

namespace {
void WriteMixture(cv::FileStorage& fs, const std::string& key, const HsvMixture& m) {
  fs << key << "{";
  fs << "hue_shift" << m.hue_shift;
  fs << "weights" << m.weights;
  fs << "components"
     << "[";
  for (size_t j = 0; j < m.means.size(); ++j) {
    fs << "{"
       << "mean" << cv::Mat(m.means[j]) << "cov" << cv::Mat(m.inv_covs[j].inv()) << "}";
  }
  fs << "]"
     << "}";
}

HsvMixture ReadMixture(const cv::FileNode& n, const std::string& path) {
  HsvMixture m;
  if (n.empty()) throw InputError(path + ": not a colour model (no mixture)");
  n["hue_shift"] >> m.hue_shift;
  std::vector<double> w;
  n["weights"] >> w;
  const cv::FileNode comps = n["components"];
  if (comps.size() != w.size() || w.empty()) throw InputError(path + ": colour model: weights and components disagree");
  size_t j = 0;
  for (const cv::FileNode& c : comps) {
    cv::Mat mean, cov;
    c["mean"] >> mean;
    c["cov"] >> cov;
    if (mean.total() != 3 || cov.rows != 3 || cov.cols != 3) throw InputError(path + ": colour model: bad component");
    mean.convertTo(mean, CV_64F);
    cov.convertTo(cov, CV_64F);
    const cv::Matx33d C(cov);
    const double det = cv::determinant(C);
    if (!(det > 0)) throw InputError(path + ": colour model: a covariance is not positive definite");
    m.weights.push_back(w[j]);
    m.means.emplace_back(mean.at<double>(0), mean.at<double>(1), mean.at<double>(2));
    m.inv_covs.push_back(C.inv());
    m.log_norms.push_back(std::log(w[j]) - 0.5 * (3 * kLog2Pi + std::log(det)));
    ++j;
  }
  return m;
}
}  // namespace

void ColorModel::Save(const std::string& path) const {
  cv::FileStorage fs(path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
  if (!fs.isOpened()) throw InputError(path + ": cannot write");
  fs << "name" << name_ << "log_prior" << log_prior_;
  WriteMixture(fs, "target", target_);
  WriteMixture(fs, "background", background_);
}

namespace {
ColorModel::Parts ReadModel(cv::FileStorage& fs, const std::string& path) {
  ColorModel::Parts p;
  fs["name"] >> p.name;
  fs["log_prior"] >> p.log_prior;
  p.target = ReadMixture(fs["target"], path);
  p.background = ReadMixture(fs["background"], path);
  return p;
}
}  // namespace

ColorModel ColorModel::FromParts(Parts p) {
  ColorModel m;
  m.name_ = std::move(p.name);
  m.log_prior_ = p.log_prior;
  m.target_ = std::move(p.target);
  m.background_ = std::move(p.background);
  m.BuildTable();
  return m;
}

ColorModel ColorModel::LoadFromString(const std::string& yaml, const std::string& source_name) {
  cv::FileStorage fs;
  try {
    fs.open(yaml, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  } catch (const cv::Exception& e) {
    throw InputError(source_name + ": not a colour model: " + e.what());
  }
  if (!fs.isOpened()) throw InputError(source_name + ": not a colour model");
  return FromParts(ReadModel(fs, source_name));
}

ColorModel ColorModel::Load(const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw InputError(path + ": cannot read a colour model: " + e.what());
  }
  if (!fs.isOpened()) throw InputError(path + ": cannot read a colour model");
  return FromParts(ReadModel(fs, path));
}

}  // namespace interceptor::perception
