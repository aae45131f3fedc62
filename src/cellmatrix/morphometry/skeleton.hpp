// Branch length from the morphological skeleton of the tissue (thesis §6.4.4).
//
// Skeleton: Zhang & Suen's parallel thinning (Commun. ACM 27, 1984), followed by the removal
// of the pixels it leaves redundant at diagonal steps (a pixel with ≥ 3 skeleton neighbours,
// two of them consecutive around it, whose removal keeps the skeleton's topology), so that
// every pixel of a branch has exactly two neighbours and end points and junctions are told
// apart by their neighbour count. Hand-written: no Debian C++ library short of OpenCV or ITK
// has a thinning, and either would be a large dependency for 60 lines.
//
// Branches: the skeleton is read as a graph whose nodes are end points (one neighbour) and
// junctions (8-connected clusters of pixels with ≥ 3 neighbours); a branch is the chain of
// pixels between two nodes (or a closed loop without nodes). The thesis measures a branch by
// deleting discs of growing radius w around its nodes until it comes loose and counting its
// pixels plus 2w; here a branch's length is the length of the polyline through its pixel
// centres from node pixel to node pixel (1 per axial step, √2 per diagonal step), which is
// the same quantity without the disc search and without undercounting diagonal branches by
// √2. It is exact along the axes and diagonals and long by up to 8.2 % in between (a branch
// at 22.5°), 5.5 % on average over directions (a curved branch). Spurs (terminal branches shorter
// than `min_spur_length`) can be pruned first: the ragged outline of a CPM tissue gives the
// skeleton many one- or two-cell spurs.
#pragma once

#include <cstdint>
#include <vector>

#include "cellmatrix/morphometry/image.hpp"
#include "cellmatrix/morphometry/morphology.hpp"

namespace cellmatrix::morphometry {

BinaryImage skeletonise(const BinaryImage& image);
// skeletonise()'s first stage alone: Zhang–Suen thinning to convergence (exposed for tests).
BinaryImage zhang_suen_thinning(const BinaryImage& image);

struct SkeletonBranch {
  std::vector<PixelOffset> pixels;  // (x, y) from one node pixel to the other, inclusive
  double length = 0.0;              // polyline length through the pixel centres, sites
  bool terminal = false;            // at least one end is an end point
  bool loop = false;                // a closed chain without nodes
};

struct SkeletonGraph {
  std::vector<SkeletonBranch> branches;
  int end_points = 0;
  int junctions = 0;  // junction clusters
};

// The branches of a skeleton (an 8-thin image, as skeletonise() gives).
SkeletonGraph skeleton_graph(const BinaryImage& skeleton);
// Removes terminal branches shorter than min_length (repeatedly, as removing a spur can make
// another branch terminal); a skeleton without junctions is left as it is.
BinaryImage prune_spurs(const BinaryImage& skeleton, double min_length);

struct SkeletonOptions {
  bool largest_component_only = true;  // the tissue, as for compactness (§6.4.4)
  double min_spur_length = 0.0;        // sites; 0 keeps every branch
  bool removal_length = false;         // also the thesis's disc-removal length (slower)
};

struct BranchStatistics {
  int count = 0;
  double mean_length = 0.0;          // sites; 0 without branches
  double total_length = 0.0;         // sites
  double mean_removal_length = 0.0;  // sites: mean disc_removal_length (if asked for)
  int end_points = 0;
  int junctions = 0;
};

// The thesis's branch length (§6.4.4): discs of growing radius w (x² + y² ≤ w²) around the
// branch's two node pixels are removed from the skeleton until what is left of the branch is
// a component of its own; the length is that component's pixel count plus 2w. A pixel counts
// 1 whatever the step, so a diagonal branch measures 1/√2 of its polyline length (as in the
// thesis). A closed loop, which has no nodes, is its pixel count; a branch the discs swallow
// before it comes loose (a stub of a few pixels between two close junctions) is its own
// pixel count.
double disc_removal_length(const BinaryImage& skeleton, const SkeletonBranch& branch);
BranchStatistics branch_statistics(const SkeletonGraph& graph);
// branch_statistics plus mean_removal_length (needs the skeleton the graph was read from).
BranchStatistics branch_statistics(const BinaryImage& skeleton, const SkeletonGraph& graph);
// Skeleton of the tissue image (optionally its largest component), spur pruning, branches.
BranchStatistics branch_lengths(const BinaryImage& tissue, const SkeletonOptions& options = {});

}  // namespace cellmatrix::morphometry
