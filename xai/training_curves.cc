#include "xai/training_curves.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "xai/csv.h"

namespace utm::xai {

std::vector<double> rollingMean(const std::vector<double>& v, int window) {
  if (window < 1) throw std::invalid_argument("rollingMean: window " + std::to_string(window));
  std::vector<double> out(v.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    sum += v[i];
    if (i >= static_cast<std::size_t>(window)) sum -= v[i - window];
    out[i] = sum / static_cast<double>(std::min<std::size_t>(i + 1, window));
  }
  return out;
}

TrainingCurves analyseTrainingCurves(const std::vector<TrainingEpisode>& episodes, int window,
                                     double goal_threshold, double collision_radius) {
  if (episodes.empty()) throw std::invalid_argument("analyseTrainingCurves: no episodes");
  if (window < 1) throw std::invalid_argument("analyseTrainingCurves: window < 1");
  TrainingCurves c;
  c.scenario = episodes.front().scenario;
  c.window = window;
  std::vector<double> g, col, ev, rew, ca;
  int above = 0;
  c.min_closest_approach = episodes.front().closest_approach;
  for (const auto& e : episodes) {
    c.episode.push_back(e.episode);
    g.push_back(e.goal ? 1.0 : 0.0);
    col.push_back(e.collision ? 1.0 : 0.0);
    ev.push_back(e.evasion ? 1.0 : 0.0);
    rew.push_back(e.reward);
    ca.push_back(e.closest_approach);
    c.min_closest_approach = std::min(c.min_closest_approach, e.closest_approach);
    if (e.closest_approach > collision_radius) ++above;
  }
  c.goal_rate = rollingMean(g, window);
  c.collision_rate = rollingMean(col, window);
  c.evasion_rate = rollingMean(ev, window);
  c.mean_reward = rollingMean(rew, window);
  c.closest_approach = rollingMean(ca, window);
  c.final_goal_rate = c.goal_rate.back();
  c.final_collision_rate = c.collision_rate.back();
  c.final_evasion_rate = c.evasion_rate.back();
  c.final_mean_reward = c.mean_reward.back();
  c.final_closest_approach = c.closest_approach.back();
  c.fraction_above_radius = static_cast<double>(above) / episodes.size();
  const std::size_t first_full = std::min<std::size_t>(window, episodes.size()) - 1;
  for (std::size_t i = first_full; i < episodes.size(); ++i) {
    if (c.goal_rate[i] >= goal_threshold) {
      c.episodes_to_goal_threshold = episodes[i].episode;
      break;
    }
  }
  return c;
}

std::vector<TrainingCurves> analyseTrainingLog(const std::vector<TrainingEpisode>& episodes,
                                               int window, double goal_threshold,
                                               double collision_radius) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<TrainingEpisode>> by;
  for (const auto& e : episodes) {
    if (!by.count(e.scenario)) order.push_back(e.scenario);
    by[e.scenario].push_back(e);
  }
  std::vector<TrainingCurves> out;
  for (const auto& s : order) {
    out.push_back(analyseTrainingCurves(by[s], window, goal_threshold, collision_radius));
  }
  return out;
}

void writeTrainingLogCsv(const std::string& path, const std::vector<TrainingEpisode>& episodes) {
  CsvWriter w(path, kTrainingLogHeader);
  for (const auto& e : episodes) {
    w.row(e.episode, e.scenario, e.goal ? 1 : 0, e.collision ? 1 : 0, e.evasion ? 1 : 0, e.reward,
          e.closest_approach);
  }
  w.close();
}

std::vector<TrainingEpisode> readTrainingLogCsv(const std::string& path) {
  const CsvTable t = readCsv(path);
  const int ie = t.column("episode"), is = t.column("scenario"), ig = t.column("goal"),
            ic = t.column("collision"), iv = t.column("evasion"), ir = t.column("reward"),
            ia = t.column("closest_approach");
  std::vector<TrainingEpisode> out;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    TrainingEpisode e;
    e.episode = static_cast<int>(t.number(r, ie));
    e.scenario = t.rows[r][is];
    e.goal = t.number(r, ig) != 0.0;
    e.collision = t.number(r, ic) != 0.0;
    e.evasion = t.number(r, iv) != 0.0;
    e.reward = t.number(r, ir);
    e.closest_approach = t.number(r, ia);
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace utm::xai
