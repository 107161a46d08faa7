"""Helper process for the cross-process FMU-state test: drives RigidFlexibleArm.fmu with fmpy's
FMU2Slave and either saves (serialized state + continuation) or restores and continues.

usage: arm_session.py save   FMU STATE_FILE RESULT_FILE
       arm_session.py resume FMU STATE_FILE RESULT_FILE
"""
import json
import math
import shutil
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

H = 0.002
SPLIT = 500   # steps before the state is taken
TOTAL = 1000


def torque(t):
    return [0.2 * math.sin(5.0 * t), 0.1 * math.cos(3.0 * t)]


def main(mode, fmu_path, state_file, result_file):
    md = read_model_description(fmu_path)
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    outputs = [v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    out_vrs = [vrs[n] for n in outputs]
    unzipdir = extract(fmu_path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=f"arm-{mode}")
    fmu.instantiate()
    if mode == "save":
        fmu.setupExperiment(startTime=0.0)
        fmu.setReal([vrs["theta1_0"], vrs["q1_0"], vrs["dq2_0"]], [0.3, 0.01, 0.05])
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        for k in range(SPLIT):
            t = k * H
            fmu.setReal([vrs["u1"], vrs["u2"]], torque(t))
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=H)
        state = fmu.getFMUstate()
        with open(state_file, "wb") as f:
            f.write(fmu.serializeFMUstate(state))
        fmu.freeFMUstate(state)
    else:
        with open(state_file, "rb") as f:
            state = fmu.deSerializeFMUstate(f.read())
        fmu.setFMUstate(state)
        fmu.freeFMUstate(state)
    for k in range(SPLIT, TOTAL):
        t = k * H
        fmu.setReal([vrs["u1"], vrs["u2"]], torque(t))
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=H)
    values = fmu.getReal(out_vrs)
    fmu.terminate()
    fmu.freeInstance()
    shutil.rmtree(unzipdir, ignore_errors=True)
    with open(result_file, "w") as f:
        json.dump({n: float(v).hex() for n, v in zip(outputs, values)}, f)


if __name__ == "__main__":
    main(*sys.argv[1:5])
