// The pick-and-place geometric domain (registered as "pick_place"): two Panda arms, boxes and
// cylinders on a table, a goal region. Grounded actions map to skills (domains/pick_place/skills.h):
//   (grasp ARM OBJ mK)   a top grasp in mode K of a resting object; a handover in mode K when
//                        the other arm holds OBJ;
//   (place ARM OBJ table) upright anywhere on the table top (5 cm from its edges);
//   (place ARM OBJ goal)  upright with its origin inside the goal region.
// Scene key: goal: {object: NAME, region: NAME} (the region is the PDDL surface `goal`).
#pragma once

#include <string>

#include "motion/motion_world.h"

namespace dvr::domains::pick_place {

struct Goal {
  std::string object;
  std::string region;
};

}  // namespace dvr::domains::pick_place
