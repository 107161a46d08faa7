/* A rig program in C against the rig slave library: one motor driving an inertia.
 * It stands for the real thing (motion-card SDK, encoder, drive): the model here is
 *   omega += tau / J * dt,  angle += omega * dt,
 * with tau as the slave hands it over (clamped to the .dcpx range, zero outside a run), and
 * J the tunable parameter as the master last set it (CFG_parameter, then DAT_parameter):
 * read again at every step.
 *
 * usage: motor_rig <slave.dcpx> [max_seconds]
 * Prints "port <n>" once listening, serves one master until it deregisters (or the time is
 * up), prints "done <steps> <faults>" and exits 0.
 * Built and run by rig/slave/tests/c_example.rs. */
#include "rig_slave.h"
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

enum { VR_TAU = 1, VR_ANGLE = 10, VR_OMEGA = 11, VR_TAU_APPLIED = 12, VR_INERTIA = 20 };

static double seconds_now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: %s <slave.dcpx> [max_seconds]\n", argv[0]);
        return 2;
    }
    double max_seconds = argc > 2 ? atof(argv[2]) : 30.0;
    char err[256];
    RigSlave *s = rig_slave_open(argv[1], "127.0.0.1", 0, 0.0, err, sizeof err);
    if (!s) {
        fprintf(stderr, "rig_slave_open: %s\n", err);
        return 1;
    }
    printf("port %u\n", (unsigned)rig_slave_port(s));
    fflush(stdout);

    double angle = 0.0, omega = 0.0, inertia = 1.0;
    long steps = 0, faults = 0;
    int registered = 0;
    double end = seconds_now() + max_seconds;
    RigEventInfo ev;
    while (seconds_now() < end) {
        if (rig_slave_wait(s, 0.05, &ev) != RIG_WAIT_EVENT)
            continue;
        switch (ev.kind) {
        case RIG_EVENT_CONFIGURE:
            registered = 1;
            inertia = rig_slave_value(s, VR_INERTIA);
            break;
        case RIG_EVENT_INITIALIZE:
            angle = 0.0;
            omega = 0.0;
            rig_slave_set_output(s, VR_ANGLE, angle);
            rig_slave_set_output(s, VR_OMEGA, omega);
            rig_slave_set_output(s, VR_TAU_APPLIED, 0.0);
            rig_slave_initialized(s);
            break;
        case RIG_EVENT_STEP: {
            double tau = rig_slave_input(s, VR_TAU); /* what the drive is told */
            inertia = rig_slave_value(s, VR_INERTIA); /* the newest DAT_parameter's */
            omega += tau / inertia * ev.dt;
            angle += omega * ev.dt;
            rig_slave_set_output(s, VR_ANGLE, angle);
            rig_slave_set_output(s, VR_OMEGA, omega);
            rig_slave_set_output(s, VR_TAU_APPLIED, tau);
            rig_slave_step_done(s);
            steps++;
            break;
        }
        case RIG_EVENT_FAULT:
            faults++; /* a real rig: drive_set_torque(0) */
            break;
        case RIG_EVENT_RESET:
            if (registered && rig_slave_state(s) == 0 /* ALIVE */)
                goto out;
            break;
        default:
            break;
        }
    }
out:
    printf("done %ld %ld\n", steps, faults);
    rig_slave_close(s);
    return 0;
}
