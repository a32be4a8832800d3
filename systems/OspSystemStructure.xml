<?xml version="1.0" encoding="UTF-8"?>
<!-- GaitSource drives SwingKnee: the gait model's thigh motion and hip
     accelerations feed the knee's thigh inputs, one communication step of
     1 ms (libcosim's fixed-step master; see README.md beside this file).
     Sources are relative to this file's folder. -->
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
    <StartTime>0.0</StartTime>
    <BaseStepSize>0.001</BaseStepSize>
    <Algorithm>fixedStep</Algorithm>
    <Simulators>
        <Simulator name="gait" source="../target/fmu/GaitSource.fmu">
            <InitialValues>
                <!-- 1 = Winter's data (splined), the same thigh as SwingKnee's built-in source 2 -->
                <InitialValue variable="source">
                    <Integer value="1"/>
                </InitialValue>
            </InitialValues>
        </Simulator>
        <Simulator name="knee" source="../target/fmu/SwingKnee.fmu">
            <InitialValues>
                <!-- 1 = the thigh from the inputs -->
                <InitialValue variable="thigh_source">
                    <Integer value="1"/>
                </InitialValue>
                <!-- 1 = use the velocity and acceleration inputs (not estimated from the angle) -->
                <InitialValue variable="thigh_derivatives">
                    <Integer value="1"/>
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
    </Connections>
</OspSystemStructure>
