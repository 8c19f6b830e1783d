"""FMUs that declare what third-party FMUs do (the Modelica Reference-FMUs among them) and
robocosim's own do not: array variables (FMI 3.0 ``<Dimension>``), a structural parameter,
only the Scheduled Execution interface, discrete inputs. Each is a test FMU of this suite
with its modelDescription.xml edited; the binary stays the test model's own, so only what
is checked before the binary is loaded may rely on the edit.
"""

from __future__ import annotations

from pathlib import Path

from tests.cosim.fmu import hostile

#: Added to VendorArm (FMI 3.0): an array output of fixed size, an array sized by a
#: structural parameter.
ARRAYS = """
    <UInt64 name="nAxes" valueReference="901" causality="structuralParameter"
            variability="fixed" start="2" description="Number of axes" />
    <Float64 name="tcp.position" valueReference="900" causality="output"
             variability="continuous" unit="mm" description="Tool centre point">
      <Dimension start="2" />
    </Float64>
    <Float64 name="axis.torques" valueReference="902" causality="output"
             variability="continuous" unit="N.mm" description="Drive torques">
      <Dimension valueReference="901" />
    </Float64>
"""


def _edit(fmu: Path, target: Path, edit) -> Path:
    xml = edit(hostile.model_description(fmu))
    return hostile.write_zip(target, hostile.members_of(fmu, {"modelDescription.xml":
                                                              xml.encode()}))


def with_arrays(vendor_arm: Path, target: Path) -> Path:
    """VendorArm with :data:`ARRAYS` declared (its binary knows nothing of them)."""
    return _edit(vendor_arm, target,
                 lambda xml: xml.replace("</ModelVariables>", ARRAYS + "</ModelVariables>"))


def scheduled_only(vendor_arm: Path, target: Path) -> Path:
    """VendorArm declaring only the Scheduled Execution interface, like the Clocks FMU."""
    def edit(xml: str) -> str:
        start = xml.index("<CoSimulation")
        end = xml.index("/>", start) + 2
        return xml[:start] + '<ScheduledExecution modelIdentifier="VendorArm" />' + xml[end:]
    return _edit(vendor_arm, target, edit)


def discrete_torques(fmu: Path, target: Path) -> Path:
    """An FMU of the bundled plant's variables whose torque inputs are discrete."""
    def edit(xml: str) -> str:
        for name in ("tau1", "tau2"):
            start = xml.index(f'name="{name}"')
            end = xml.index(">", start)
            xml = xml[:start] + xml[start:end].replace('variability="continuous"',
                                                       'variability="discrete"') + xml[end:]
        return xml
    return _edit(fmu, target, edit)
