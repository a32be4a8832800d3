<?xml version="1.0" encoding="UTF-8"?>
<!-- GaitSource drives SwingKnee, whose MR damper SwingController commands
     from the knee angle: one communication step of 1 ms, the controller's
     sample period (libcosim's fixed-step master; see ../README.md). The same
     system as SystemStructure.ssd beside this file. Sources are relative to
     this file's folder. -->
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
    <StartTime>0.0</StartTime>
    <BaseStepSize>0.001</BaseStepSize>
    <Algorithm>fixedStep</Algorithm>
    <Simulators>
        <Simulator name="gait" source="../../target/fmu/GaitSource.fmu">
            <InitialValues>
                <!-- 1 = Winter's data (splined), the same thigh as SwingKnee's built-in source 2 -->
                <InitialValue variable="source">
                    <Integer value="1"/>
                </InitialValue>
            </InitialValues>
        </Simulator>
        <Simulator name="knee" source="../../target/fmu/SwingKnee.fmu">
            <InitialValues>
                <!-- 1 = the MR damper, commanded -->
                <InitialValue variable="damper">
                    <Integer value="1"/>
                </InitialValue>
                <!-- 1 = the thigh from the inputs -->
                <InitialValue variable="thigh_source">
                    <Integer value="1"/>
                </InitialValue>
                <!-- 1 = use the velocity and acceleration inputs -->
                <InitialValue variable="thigh_derivatives">
                    <Integer value="1"/>
                </InitialValue>
                <!-- field off: no viscous damping -->
                <InitialValue variable="c_o">
                    <Real value="0"/>
                </InitialValue>
                <InitialValue variable="f_c">
                    <Real value="0"/>
                </InitialValue>
                <!-- the accumulator offset of the Table 1 fit (docs/study.md) -->
                <InitialValue variable="f_o">
                    <Real value="-97.04"/>
                </InitialValue>
                <!-- full field adds Table 1's whole c_o range -->
                <InitialValue variable="field_c_o">
                    <Real value="1000"/>
                </InitialValue>
                <InitialValue variable="field_f_c">
                    <Real value="0"/>
                </InitialValue>
            </InitialValues>
        </Simulator>
        <Simulator name="controller" source="../../target/fmu/SwingController.fmu">
            <InitialValues>
                <!-- 3 = the phase-based law -->
                <InitialValue variable="controller">
                    <Integer value="3"/>
                </InitialValue>
                <InitialValue variable="base_command">
                    <Real value="0.05"/>
                </InitialValue>
                <!-- rad -->
                <InitialValue variable="flexion_onset">
                    <Real value="0.7"/>
                </InitialValue>
                <!-- 1/rad -->
                <InitialValue variable="flexion_gain">
                    <Real value="5"/>
                </InitialValue>
                <!-- rad -->
                <InitialValue variable="extension_onset">
                    <Real value="0.5"/>
                </InitialValue>
                <!-- 1/rad -->
                <InitialValue variable="extension_gain">
                    <Real value="2"/>
                </InitialValue>
            </InitialValues>
        </Simulator>
    </Simulators>
    <Connections>
        <VariableConnection>
            <Variable simulator="gait" name="thigh_angle"/>
            <Variable simulator="knee" name="thigh_angle"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="gait" name="thigh_angular_velocity"/>
            <Variable simulator="knee" name="thigh_angular_velocity"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="gait" name="thigh_angular_acceleration"/>
            <Variable simulator="knee" name="thigh_angular_acceleration"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="gait" name="hip_acceleration_x"/>
            <Variable simulator="knee" name="hip_acceleration_x"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="gait" name="hip_acceleration_y"/>
            <Variable simulator="knee" name="hip_acceleration_y"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="knee" name="knee_angle"/>
            <Variable simulator="controller" name="knee_angle"/>
        </VariableConnection>
        <VariableConnection>
            <Variable simulator="controller" name="damper_command"/>
            <Variable simulator="knee" name="damper_command"/>
        </VariableConnection>
    </Connections>
</OspSystemStructure>
