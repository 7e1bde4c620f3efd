// A C interface to the calls densemerge makes of libsumo's C++ API
// (libsumocpp.so of the pinned eclipse-sumo), for src/sumo/cpp_api.rs.
//
// Every function returns 0 when the call succeeded and 1 when SUMO raised;
// dm_error() then tells what SUMO said. Strings and arrays handed out stay
// valid until the next call of the same function on the same thread.

#include <libsumo/libsumo.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

namespace {

thread_local std::string last_error;

template <typename F>
int guarded(F&& call) {
    try {
        call();
        return 0;
    } catch (const std::exception& e) {
        last_error = e.what();
    } catch (...) {
        last_error = "an unknown C++ exception";
    }
    return 1;
}

// Appends `text` and a NUL to `out` (lists handed out NUL-separated).
void push_nul_terminated(std::string& out, const std::string& text) {
    out.append(text);
    out.push_back('\0');
}

double double_of(const libsumo::TraCIResults& vars, int key) {
    auto it = vars.find(key);
    auto value = it == vars.end() ? nullptr : std::dynamic_pointer_cast<libsumo::TraCIDouble>(it->second);
    if (!value) {
        throw libsumo::TraCIException("variable " + std::to_string(key) + " missing from the context subscription");
    }
    return value->value;
}

}  // namespace

extern "C" {

/// One observation: the clock, the ego, the cars around it, SUMO's collisions.
struct DmView {
    double time_s;
    int32_t ego_present;
    /// x, y (m), angle (navigation degrees), speed (m/s) of the ego.
    double ego[4];
    size_t n_cars;
    /// Per car: x, y, angle, speed, acceleration.
    const double* cars;
    /// The cars' ids, each NUL-terminated, in the order of `cars`.
    const char* car_ids;
    size_t n_collisions;
    /// collider and victim of each collision, each NUL-terminated.
    const char* collisions;
};

const char* dm_error() { return last_error.c_str(); }

int dm_start(const char* const* argv, size_t argc) {
    return guarded([&] {
        std::vector<std::string> args(argv, argv + argc);
        libsumo::Simulation::start(args);
    });
}

int dm_close() {
    return guarded([] { libsumo::Simulation::close(); });
}

int dm_step() {
    return guarded([] { libsumo::Simulation::step(); });
}

int dm_version(const char** text) {
    static thread_local std::string version;
    return guarded([&] {
        version = libsumo::Simulation::getVersion().second;
        *text = version.c_str();
    });
}

int dm_counts(int64_t* loaded, int64_t* departed) {
    return guarded([&] {
        *loaded = libsumo::Simulation::getLoadedNumber();
        *departed = libsumo::Simulation::getDepartedNumber();
    });
}

int dm_has_vehicle(const char* id, int32_t* present) {
    return guarded([&] {
        *present = 0;
        for (const std::string& v : libsumo::Vehicle::getIDList()) {
            if (v == id) {
                *present = 1;
                break;
            }
        }
    });
}

int dm_subscribe_context(const char* ego, double range_m) {
    return guarded([&] {
        libsumo::Vehicle::subscribeContext(
            ego, libsumo::CMD_GET_VEHICLE_VARIABLE, range_m,
            {libsumo::VAR_POSITION, libsumo::VAR_ANGLE, libsumo::VAR_SPEED, libsumo::VAR_ACCELERATION});
    });
}

int dm_pose(const char* id, double* pose) {
    return guarded([&] {
        const libsumo::TraCIPosition p = libsumo::Vehicle::getPosition(id);
        pose[0] = p.x;
        pose[1] = p.y;
        pose[2] = libsumo::Vehicle::getAngle(id);
        pose[3] = libsumo::Vehicle::getSpeed(id);
    });
}

int dm_observe(const char* ego, DmView* view) {
    static thread_local std::vector<double> cars;
    static thread_local std::string car_ids;
    static thread_local std::string collisions;
    return guarded([&] {
        view->time_s = libsumo::Simulation::getTime();
        view->ego_present = 0;
        try {
            const libsumo::TraCIPosition p = libsumo::Vehicle::getPosition(ego);
            view->ego[0] = p.x;
            view->ego[1] = p.y;
            view->ego_present = 1;
        } catch (const std::exception&) {
            // Not (or no longer) in the simulation.
        }
        if (view->ego_present) {
            view->ego[2] = libsumo::Vehicle::getAngle(ego);
            view->ego[3] = libsumo::Vehicle::getSpeed(ego);
        }
        cars.clear();
        car_ids.clear();
        for (const auto& [id, vars] : libsumo::Vehicle::getContextSubscriptionResults(ego)) {
            auto position = vars.find(libsumo::VAR_POSITION);
            auto p = position == vars.end()
                         ? nullptr
                         : std::dynamic_pointer_cast<libsumo::TraCIPosition>(position->second);
            if (!p) {
                throw libsumo::TraCIException(id + ": position missing from the context subscription");
            }
            cars.insert(cars.end(), {p->x, p->y, double_of(vars, libsumo::VAR_ANGLE),
                                     double_of(vars, libsumo::VAR_SPEED),
                                     double_of(vars, libsumo::VAR_ACCELERATION)});
            push_nul_terminated(car_ids, id);
        }
        collisions.clear();
        const std::vector<libsumo::TraCICollision> reported = libsumo::Simulation::getCollisions();
        for (const libsumo::TraCICollision& c : reported) {
            push_nul_terminated(collisions, c.collider);
            push_nul_terminated(collisions, c.victim);
        }
        view->n_cars = cars.size() / 5;
        view->cars = cars.data();
        view->car_ids = car_ids.data();
        view->n_collisions = reported.size();
        view->collisions = collisions.data();
    });
}

/// A vehicle's type: length, width (m), maximum speed, allowed speed (m/s),
/// tau (s), minGap (m), accel, decel (m/s²) into `values`; its type id.
int dm_vehicle_type(const char* id, double* values, const char** type_id) {
    static thread_local std::string type;
    return guarded([&] {
        values[0] = libsumo::Vehicle::getLength(id);
        values[1] = libsumo::Vehicle::getWidth(id);
        values[2] = libsumo::Vehicle::getMaxSpeed(id);
        values[3] = libsumo::Vehicle::getAllowedSpeed(id);
        values[4] = libsumo::Vehicle::getTau(id);
        values[5] = libsumo::Vehicle::getMinGap(id);
        values[6] = libsumo::Vehicle::getAccel(id);
        values[7] = libsumo::Vehicle::getDecel(id);
        type = libsumo::Vehicle::getTypeID(id);
        *type_id = type.c_str();
    });
}

int dm_set_speed_mode(const char* id, int32_t mode) {
    return guarded([&] { libsumo::Vehicle::setSpeedMode(id, mode); });
}

int dm_set_lane_change_mode(const char* id, int32_t mode) {
    return guarded([&] { libsumo::Vehicle::setLaneChangeMode(id, mode); });
}

int dm_lane_change_mode(const char* id, int32_t* mode) {
    return guarded([&] { *mode = libsumo::Vehicle::getLaneChangeMode(id); });
}

int dm_set_speed(const char* id, double speed_mps) {
    return guarded([&] { libsumo::Vehicle::setSpeed(id, speed_mps); });
}

int dm_set_acceleration(const char* id, double accel_mps2, double duration_s) {
    return guarded([&] { libsumo::Vehicle::setAcceleration(id, accel_mps2, duration_s); });
}

int dm_move_to_xy(const char* id, const char* edge, int32_t lane, double x, double y, double angle,
                  int32_t keep_route) {
    return guarded([&] { libsumo::Vehicle::moveToXY(id, edge, lane, x, y, angle, keep_route); });
}

int dm_add_vehicle(const char* id, const char* route, const char* type, const char* lane, const char* pos,
                   const char* speed) {
    return guarded([&] { libsumo::Vehicle::add(id, route, type, "now", lane, pos, speed); });
}

int dm_move_to(const char* id, const char* lane, double pos_m) {
    return guarded([&] { libsumo::Vehicle::moveTo(id, lane, pos_m); });
}

}  // extern "C"
