// Pinocchio 4.1 + coal 3.0.3 side of tools/bench/vs_coal.sh: panda self-collision on the
// exact collision meshes, timed as arkad's `collision_check` and `collision_distance` are.
//
//   vs_coal URDF SRDF PACKAGE_DIR [--iters N] [--reps R] [--pool P] [--seed S]
//
// The GeometryModel is built as tests/data/reference/collision_panda.json was: the URDF's
// COLLISION geometry (each STL a BVHModel<OBBRSS> over its raw triangles), every pair of
// objects on different joints (addAllCollisionPairs), minus the SRDF's disable_collisions
// (removeCollisionPairs), then the model reduced to 7 joints with the finger joints locked at
// 0 (buildReducedModel, model and geometry together).
//
// Timed, per call, over a pool of P configurations uniform within the joint limits:
//   collision_check    computeCollisions(model, data, geom, geom_data, q, true):
//                      forward kinematics, geometry placements, collide() pair by pair,
//                      stopping at the first collision;
//   collision_distance computeDistances(model, data, geom, geom_data, q): forward
//                      kinematics, placements, distance() with nearest points for every pair.
// Each is a loop of N calls repeated R times after a warm-up of N/10; printed is the median of
// the R per-call means (ns) as "key ns", plus the pool's colliding fraction and pair count.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <pinocchio/algorithm/geometry.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/collision/collision.hpp>
#include <pinocchio/collision/distance.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/parsers/srdf.hpp>
#include <pinocchio/parsers/urdf.hpp>

namespace pin = pinocchio;

static inline void clobber() { asm volatile("" ::: "memory"); }

template<class F>
static double median_ns(std::size_t iters, int reps, std::size_t pool, F && f)
{
  for (std::size_t i = 0; i < iters / 10; ++i)
    f(i % pool);
  std::vector<double> per_call;
  for (int r = 0; r < reps; ++r)
  {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t i = 0, k = 0; i < iters; ++i)
    {
      f(k);
      clobber();
      if (++k == pool)
        k = 0;
    }
    const auto t1 = std::chrono::steady_clock::now();
    per_call.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / double(iters));
  }
  std::sort(per_call.begin(), per_call.end());
  return per_call[per_call.size() / 2];
}

int main(int argc, char ** argv)
{
  if (argc < 4)
  {
    std::fprintf(stderr, "usage: %s URDF SRDF PACKAGE_DIR [--iters N] [--reps R] [--pool P] [--seed S]\n", argv[0]);
    return 2;
  }
  const std::string urdf = argv[1], srdf = argv[2], package_dir = argv[3];
  std::size_t iters = 20000, pool = 256;
  int reps = 3;
  unsigned long seed = 20;
  for (int i = 4; i + 1 < argc; i += 2)
  {
    const std::string flag = argv[i];
    const unsigned long v = std::strtoul(argv[i + 1], nullptr, 10);
    if (flag == "--iters") iters = v;
    else if (flag == "--reps") reps = int(v);
    else if (flag == "--pool") pool = v;
    else if (flag == "--seed") seed = v;
    else { std::fprintf(stderr, "unknown flag %s\n", flag.c_str()); return 2; }
  }

  pin::Model full;
  pin::urdf::buildModel(urdf, full);
  pin::GeometryModel full_geom;
  pin::urdf::buildGeom(full, urdf, pin::COLLISION, full_geom, std::vector<std::string>{package_dir});
  full_geom.addAllCollisionPairs();
  pin::srdf::removeCollisionPairs(full, full_geom, srdf);
  std::vector<pin::JointIndex> locked;
  for (const char * name : {"panda_finger_joint1", "panda_finger_joint2"})
    locked.push_back(full.getJointId(name));
  pin::Model model;
  std::vector<pin::GeometryModel> reduced_geoms;
  pin::buildReducedModel(full, std::vector<pin::GeometryModel>{full_geom}, locked,
                         pin::neutral(full), model, reduced_geoms);
  const pin::GeometryModel & geom = reduced_geoms[0];
  pin::Data data(model);
  pin::GeometryData geom_data(geom);

  std::mt19937_64 rng(seed);
  std::vector<Eigen::VectorXd> qs(pool);
  for (auto & q : qs)
  {
    q.resize(model.nq);
    for (int j = 0; j < model.nq; ++j)
      q[j] = std::uniform_real_distribution<double>(model.lowerPositionLimit[j],
                                                    model.upperPositionLimit[j])(rng);
  }
  std::size_t colliding = 0;
  for (const auto & q : qs)
    colliding += pin::computeCollisions(model, data, geom, geom_data, q, true) ? 1 : 0;

  volatile double sink = 0.0;
  const double check = median_ns(iters, reps, pool, [&](std::size_t k) {
    sink = sink + double(pin::computeCollisions(model, data, geom, geom_data, qs[k], true));
  });
  const double distance = median_ns(iters, reps, pool, [&](std::size_t k) {
    sink = sink + double(pin::computeDistances(model, data, geom, geom_data, qs[k]));
  });
  std::printf("pairs %zu\n", geom.collisionPairs.size());
  std::printf("colliding_fraction %.4f\n", double(colliding) / double(pool));
  std::printf("collision_check %.1f\n", check);
  std::printf("collision_distance %.1f\n", distance);
  return 0;
}
