"""Instances of the packed FMU through FMPy's FMU2Slave, the C API as a Python host drives
it call by call: instantiate/free cycles (failed instantiations among them), fmi2Reset, FMU
states (get, set, serialize, deserialize into another instance, free) and two instances side
by side.

Natively these take well under a second. They are the workload of scripts/valgrind-fmpy.sh,
which runs them under memcheck to check that the shipped HydraulicTensioner.so neither leaks
nor touches invalid memory when a real importer (ctypes, fmpy's logger proxy) drives it:
every instance, FMU state and serialized buffer made here is released again.
"""

import math

import pytest

from conftest import AMPLITUDE, FREQUENCY

H = 1e-5  # communication step, s
CYCLES = 10  # instantiate/free cycles (each also one failed instantiation)


@pytest.fixture(scope="module")
def unpacked(fmu, tmp_path_factory):
    """(model description, directory of the extracted FMU)."""
    import fmpy

    directory = fmpy.extract(fmu, unzipdir=str(tmp_path_factory.mktemp("unpacked")))
    return fmpy.read_model_description(fmu), directory


@pytest.fixture(scope="module")
def vrs(unpacked):
    md, _ = unpacked
    return {v.name: v.valueReference for v in md.modelVariables}


def new_slave(unpacked, name, guid=None):
    """An FMU2Slave (loads the library; freeInstance() unloads it again)."""
    from fmpy.fmi2 import FMU2Slave

    md, directory = unpacked
    return FMU2Slave(guid=guid or md.guid, unzipDirectory=directory,
                     modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)


def initialize(slave, logging=False):
    slave.instantiate(loggingOn=logging)
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()


def drive(slave, vrs, start, steps):
    """`steps` communication steps of the sinusoidal excitation from step index `start`;
    returns plunger.F and chamber.p after each."""
    w = 2 * math.pi * FREQUENCY
    rows = []
    for k in range(start, start + steps):
        t = k * H
        slave.setReal([vrs["plunger.s"], vrs["plunger.v"]],
                      [AMPLITUDE * math.sin(w * t), AMPLITUDE * w * math.cos(w * t)])
        slave.doStep(currentCommunicationPoint=t, communicationStepSize=H)
        rows.append(tuple(slave.getReal([vrs["plunger.F"], vrs["chamber.p"]])))
    return rows


def test_instantiate_free_cycles(unpacked, vrs):
    from fmpy.fmi1 import FMICallException

    first = None
    for k in range(CYCLES):
        slave = new_slave(unpacked, f"cycle{k}")
        initialize(slave, logging=k % 2 == 0)
        rows = drive(slave, vrs, 0, 5)
        state = slave.getFMUstate()
        again = slave.deSerializeFMUstate(slave.serializeFMUstate(state))
        slave.setFMUstate(again)
        slave.freeFMUstate(state)
        slave.freeFMUstate(again)
        if k % 3 == 0:
            slave.reset()
        else:
            slave.terminate()
        slave.freeInstance()
        assert all(math.isfinite(x) for row in rows for x in row)
        first = first or rows
        assert rows == first, f"cycle {k} differs from cycle 0"

        # A wrong GUID: fmi2Instantiate logs why and returns NULL, fmpy raises.
        bad = new_slave(unpacked, f"bad{k}", guid="{not-the-guid}")
        with pytest.raises(Exception, match="Failed to instantiate"):
            bad.instantiate()
        bad.freeLibrary()

        # A refused call in a live instance: doStep before initialization.
        early = new_slave(unpacked, f"early{k}")
        early.instantiate()
        with pytest.raises(FMICallException):
            early.doStep(currentCommunicationPoint=0.0, communicationStepSize=H)
        early.freeInstance()


def test_reset_reruns_identically(unpacked, vrs):
    slave = new_slave(unpacked, "reset")
    initialize(slave)
    before = drive(slave, vrs, 0, 200)
    slave.reset()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    after = drive(slave, vrs, 0, 200)
    slave.terminate()
    slave.freeInstance()
    assert after == before


def test_fmu_state_rolls_back_into_the_same_and_another_instance(unpacked, vrs):
    a = new_slave(unpacked, "a")
    b = new_slave(unpacked, "b")  # side by side with a
    initialize(a)
    initialize(b)
    drive(a, vrs, 0, 100)
    drive(b, vrs, 0, 30)  # b elsewhere, to be overwritten by a's state
    state = a.getFMUstate()
    serialized = a.serializeFMUstate(state)
    ahead = drive(a, vrs, 100, 50)

    a.setFMUstate(state)
    assert drive(a, vrs, 100, 50) == ahead, "rollback in the same instance"

    into_b = b.deSerializeFMUstate(serialized)
    b.setFMUstate(into_b)
    assert drive(b, vrs, 100, 50) == ahead, "a's serialized state in instance b"

    a.freeFMUstate(state)
    b.freeFMUstate(into_b)
    for slave in (a, b):
        slave.terminate()
        slave.freeInstance()
