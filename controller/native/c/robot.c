/* The struct's layout, for the binding to check its own against, and the workspace size. */
#include <stddef.h>

#include "robot.h"
#include "scratch.h"

#define RC_FIELDS(X)                                                                     \
    X(n) X(m_pos) X(orient) X(tip) X(L) X(n_physical) X(nf) X(ns) X(nb) X(pk) X(pd)      \
    X(gravity) X(frame_parent) X(frame_kind) X(frame_joint) X(frame_R) X(frame_axis)     \
    X(frame_slots) X(slot_param) X(slot_dir) X(slot_travel) X(joint_frame) X(joint_slot) \
    X(path_joint) X(task_rows) X(body_frame) X(body_mass) X(body_com) X(body_inertia)    \
    X(body_Rin) X(length_index) X(ak_param) X(named_k) X(Tk_inv) X(ad_kind) X(ad_body)   \
    X(ad_e) X(ad_j) X(ad_l) X(named_d) X(Td_inv)

#define RC_OFFSET(field) (int64_t)offsetof(rc_robot, field),

RC_API int64_t rc_robot_layout(int64_t *out, int64_t capacity)
{
    const int64_t layout[] = {(int64_t)sizeof(rc_robot), RC_FIELDS(RC_OFFSET)};
    const int64_t count = (int64_t)(sizeof layout / sizeof layout[0]);
    for (int64_t k = 0; k < count && k < capacity; k++)
        out[k] = layout[k];
    return count;
}

RC_API int64_t rc_workspace_size(const rc_robot *d)
{
    rc_scratch sc;
    return rc_layout(d, NULL, &sc);
}
