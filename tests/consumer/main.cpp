#include <iostream>
#include <motion/bvh.hpp>
#include <motion/kinematics.hpp>

int main(int argc, char** argv) {
    if (argc != 2) return 2;
    const motion::clip c = motion::load_bvh(argv[1]);
    std::cout << c.skeleton.joint_count() << " joints, pelvis "
              << c.skeleton.points[motion::find_pelvis(c)].name << "\n";
    return 0;
}
