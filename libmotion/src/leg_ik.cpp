#include <algorithm>
#include <cmath>
#include <motion/kinematics.hpp>
#include <motion/leg_ik.hpp>

namespace motion {

two_joint_solution solve_two_joint(const Eigen::Vector3d& hip, const Eigen::Vector3d& knee,
                                   const Eigen::Vector3d& ankle, const Eigen::Vector3d& target) {
    const double thigh = (knee - hip).norm(), shin = (ankle - knee).norm();
    Eigen::Vector3d toward = target - hip;
    double reach = toward.norm();
    two_joint_solution out;
    // A leg of a few micro-units cannot be bent: leave it as it is.
    if (thigh < 1e-12 || shin < 1e-12 || reach < 1e-12) return {knee, ankle, false};
    toward /= reach;
    const double longest = thigh + shin, shortest = std::abs(thigh - shin);
    if (reach > longest || reach < shortest) {
        out.reached = false;
        reach = std::clamp(reach, shortest, longest);
    }
    // The bending plane: the knee's side of the line from the hip toward the target.
    Eigen::Vector3d side = (knee - hip) - (knee - hip).dot(toward) * toward;
    if (side.norm() < 1e-9 * thigh) {
        // A straight leg: bend forward of the current knee-ankle line, or any perpendicular.
        side = (ankle - knee) - (ankle - knee).dot(toward) * toward;
        if (side.norm() < 1e-9 * shin) side = toward.unitOrthogonal();
    }
    side.normalize();
    // The law of cosines: the angle at the hip between the thigh and the hip-target line.
    const double cos_hip =
        std::clamp((thigh * thigh + reach * reach - shin * shin) / (2 * thigh * reach), -1.0, 1.0);
    const double sin_hip = std::sqrt(1 - cos_hip * cos_hip);
    out.knee = hip + thigh * (cos_hip * toward + sin_hip * side);
    out.ankle = hip + reach * toward;
    return out;
}

bool reach_with_leg(clip& c, int frame, const leg& l, const Eigen::Vector3d& target) {
    const world_transform hip = point_world_transform(c, frame, l.hip);
    const world_transform knee = point_world_transform(c, frame, l.knee);
    const world_transform ankle = point_world_transform(c, frame, l.ankle);
    const two_joint_solution s = solve_two_joint(hip.position, knee.position, ankle.position, target);
    auto rotations = c.rotations_at(frame);
    const Eigen::Quaterniond above_hip =
        c.skeleton.points[l.hip].parent >= 0
            ? point_world_transform(c, frame, c.skeleton.points[l.hip].parent).rotation
            : Eigen::Quaterniond::Identity();
    // The hip turns the thigh onto its new direction; the knee, the shin onto its own.
    const Eigen::Quaterniond turn_hip =
        Eigen::Quaterniond::FromTwoVectors(knee.position - hip.position, s.knee - hip.position);
    const Eigen::Quaterniond hip_world = (turn_hip * hip.rotation).normalized();
    const Eigen::Quaterniond knee_world_before = turn_hip * knee.rotation;
    const Eigen::Vector3d shin_before = turn_hip * (ankle.position - knee.position);
    const Eigen::Quaterniond turn_knee = Eigen::Quaterniond::FromTwoVectors(shin_before, s.ankle - s.knee);
    const Eigen::Quaterniond knee_world = (turn_knee * knee_world_before).normalized();
    // Joints between hip and knee, or knee and ankle, would need their own turns; legs of real
    // skeletons have none, and the chain is read so (feet.hpp).
    rotations[l.hip] = (above_hip.conjugate() * hip_world).normalized();
    rotations[l.knee] = (hip_world.conjugate() * knee_world).normalized();
    rotations[l.ankle] = (knee_world.conjugate() * ankle.rotation).normalized();
    return s.reached;
}

}  // namespace motion
