"""The arm of set A in Exudyn (https://github.com/jgerstmayr/EXUDYN), an independent
geometrically exact multibody code: link 1 and the hub rigid bodies on revolute joints, link 2
as large-deformation Bernoulli-Euler cable elements (ObjectANCFCable2D, nearly inextensible)
clamped to the hub, the tip body clamped to the last node. A torque series held over each
communication step (zero-order hold) is replayed open loop; the result is sampled at the end of
every step. Used by test_exact_vs_exudyn.py and scripts/bench-exact.py; docs/exact-model.md,
"Against Exudyn", says what was measured.

Undamped only (zeta_i = mu_j = 0): the plant's modal damping has no exact counterpart in a
cable-element model."""
import math

import numpy as np

SET_A = dict(L1=0.5, L2=0.5, J1=0.1 + 0.1 * 0.5 ** 2 / 3, m_hub=1.0, J_hub=0.1, rho=0.2, EI=1.0,
             m_tip=0.1, J_tip=5e-4)


def replay(torques, dt=0.002, params=SET_A, elements=16, h=62.5e-6, axial_stiffness=1e6,
           theta2_0=0.0):
    """Runs the torque series `torques` (n x 2: u1, u2, each held over one step of dt) and
    returns a dict of arrays at t = dt, 2 dt, ...: theta1, theta2, w_tip (the tip's transverse
    coordinate in the frame of the clamped tangent), x_tip, y_tip."""
    import exudyn as exu
    from exudyn.itemInterface import (NodeRigidBody2D, ObjectRigidBody2D, ObjectGround,
                                      MarkerBodyRigid, MarkerBodyPosition, ObjectJointRevolute2D,
                                      NodePoint2DSlope1, ObjectANCFCable2D, MarkerNodeRigid,
                                      ObjectJointGeneric, LoadTorqueVector, SensorNode)
    p = params
    torques = np.asarray(torques, dtype=float)
    steps = len(torques)
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    ground = mbs.AddObject(ObjectGround())
    th2 = theta2_0
    # link 1 (with hub 1): its node at joint 1, inertia J1 about it
    n1 = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[0, 0, 0]))
    b1 = mbs.AddObject(ObjectRigidBody2D(nodeNumber=n1, mass=1.0, inertia=p["J1"]))
    mg = mbs.AddMarker(MarkerBodyPosition(bodyNumber=ground, localPosition=[0, 0, 0]))
    m1 = mbs.AddMarker(MarkerBodyPosition(bodyNumber=b1, localPosition=[0, 0, 0]))
    mbs.AddObject(ObjectJointRevolute2D(markerNumbers=[mg, m1]))
    # the hub at joint 2
    nh = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[p["L1"], 0, th2]))
    bh = mbs.AddObject(ObjectRigidBody2D(nodeNumber=nh, mass=p["m_hub"], inertia=p["J_hub"]))
    m1e = mbs.AddMarker(MarkerBodyPosition(bodyNumber=b1, localPosition=[p["L1"], 0, 0]))
    mh = mbs.AddMarker(MarkerBodyPosition(bodyNumber=bh, localPosition=[0, 0, 0]))
    mbs.AddObject(ObjectJointRevolute2D(markerNumbers=[m1e, mh]))
    # link 2: cable elements along the hub's x axis
    le = p["L2"] / elements
    c, s = math.cos(th2), math.sin(th2)
    nodes = [mbs.AddNode(NodePoint2DSlope1(
        referenceCoordinates=[p["L1"] + k * le * c, k * le * s, c, s])) for k in range(elements + 1)]
    for k in range(elements):
        mbs.AddObject(ObjectANCFCable2D(nodeNumbers=[nodes[k], nodes[k + 1]], length=le,
                                        massPerLength=p["rho"], bendingStiffness=p["EI"],
                                        axialStiffness=axial_stiffness))
    clamp = dict(constrainedAxes=[1, 1, 0, 0, 0, 1])
    mhr = mbs.AddMarker(MarkerBodyRigid(bodyNumber=bh, localPosition=[0, 0, 0]))
    mn0 = mbs.AddMarker(MarkerNodeRigid(nodeNumber=nodes[0]))
    mbs.AddObject(ObjectJointGeneric(markerNumbers=[mhr, mn0], **clamp))
    # the tip body on the last node
    tip = [p["L1"] + p["L2"] * c, p["L2"] * s]
    nt = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[tip[0], tip[1], th2]))
    bt = mbs.AddObject(ObjectRigidBody2D(nodeNumber=nt, mass=p["m_tip"], inertia=p["J_tip"]))
    mtr = mbs.AddMarker(MarkerBodyRigid(bodyNumber=bt, localPosition=[0, 0, 0]))
    mnl = mbs.AddMarker(MarkerNodeRigid(nodeNumber=nodes[-1]))
    mbs.AddObject(ObjectJointGeneric(markerNumbers=[mnl, mtr], **clamp))

    def held(t, column):
        """The torque of the step containing t; at a switching instant the mean of the two
        steps (the generalized-alpha scheme samples loads there: without the mean the held
        torque lags by half a step)."""
        k = t / dt
        j = round(k)
        if abs(k - j) < 1e-7:
            before = torques[min(max(j - 1, 0), steps - 1), column]
            after = torques[min(j, steps - 1), column]
            return 0.5 * (before + after)
        return torques[min(int(math.floor(k)), steps - 1), column]

    # u2 turns the hub against link 1; u1 turns link 1 against the ground
    mbs.AddLoad(LoadTorqueVector(markerNumber=mhr, loadVectorUserFunction=lambda mbs, t, v: [0, 0, held(t, 1)]))
    m1r = mbs.AddMarker(MarkerBodyRigid(bodyNumber=b1, localPosition=[0, 0, 0]))
    mbs.AddLoad(LoadTorqueVector(markerNumber=m1r,
                                 loadVectorUserFunction=lambda mbs, t, v: [0, 0, held(t, 0) - held(t, 1)]))
    sensors = {}
    for name, node, kind in [("link1", n1, exu.OutputVariableType.Coordinates),
                             ("hub", nh, exu.OutputVariableType.Coordinates),
                             ("tip", nodes[-1], exu.OutputVariableType.Position)]:
        sensors[name] = mbs.AddSensor(SensorNode(nodeNumber=node, storeInternal=True, writeToFile=False,
                                                 outputVariableType=kind))
    mbs.Assemble()
    settings = exu.SimulationSettings()
    settings.timeIntegration.endTime = steps * dt
    settings.timeIntegration.numberOfSteps = int(round(steps * dt / h))
    settings.timeIntegration.verboseMode = 0
    settings.timeIntegration.newton.relativeTolerance = 1e-10
    settings.timeIntegration.newton.absoluteTolerance = 1e-7
    settings.solution.file.write = False
    settings.solution.sensors.writePeriod = dt
    exu.SolveDynamic(mbs, settings, showHints=False, storeSolver=False)
    link1 = mbs.GetSensorStoredData(sensors["link1"])
    hub = mbs.GetSensorStoredData(sensors["hub"])
    tipd = mbs.GetSensorStoredData(sensors["tip"])
    # the sensors write at t = 0, dt, ...: keep the ends of the steps
    times = np.arange(1, steps + 1) * dt

    def at(data, col):
        return np.interp(times, data[:, 0], data[:, col])

    th1 = at(link1, 3)
    phi = at(hub, 3) + th2
    hx, hy = at(hub, 1) + p["L1"], at(hub, 2)
    # a Position sensor reports the current position (reference included)
    tx, ty = at(tipd, 1), at(tipd, 2)
    w = -(tx - hx) * np.sin(phi) + (ty - hy) * np.cos(phi)
    return dict(time=times, theta1=th1, theta2=phi - th1, w_tip=w, x_tip=tx, y_tip=ty)
