# yaml-language-server: $schema=../../../src/yori/schemas/json/recipe.schema.json
# The worked two-arm example of docs/recipes.md: the left arm holds the pan stiffly while the
# right arm sweeps the steak in it with the compliant squeegee.
yori: 1
kind: recipe
name: two_arm_sweep
description: A steak seared on the induction pan and swept in it with the squeegee.
kitchen: kitchens/yori_cell.yaml
params:
  pan_temp: 220 degC
  sear_time: 90 s
steps:
  - appliance: {device: cooktop, command: hold, setpoint: "${pan_temp}"}
  - parallel:
      left:
        - use: motions/pick.yaml
          with: {arm: left, object: steak, at: shelf.slot_2}
        - move: {arm: left, pose: ready}
    name: fetch the steak
  - wait: {until: cooktop.at_temperature, timeout: 600 s}
  - parallel:
      left:
        - transport: {arm: left, object: steak, to: cooktop.steak_spot}
        - release: {arm: left, object: steak}
        - move: {arm: left, pose: ready}
    name: steak into the pan
  - appliance: {device: cooktop, command: start_timer, duration: "${sear_time}"}
  - parallel:
      right:
        - tool_change: {arm: right, tool: squeegee}
        - move: {arm: right, pose: ready}
    name: fetch the squeegee while the steak sears
  - wait: {until: cooktop.timer_done, timeout: 300 s}
  - appliance: {device: cooktop, command: "off"}
  - parallel:
      left:
        - move: {arm: left, to: spice_dispenser.pan_face}
          name: empty hand by the dispenser (sets the waist to 60 deg)
        - tool_change: {arm: left, tool: induction_pan}
      right:
        - wait: {duration: 3.6 s}
          name: squeegee still while the left arm takes the pan
        - move: {arm: right, to: spice_dispenser.squeegee_face}
        - move: {arm: right, to: cooktop.squeegee_wait}
    name: take the pan, squeegee over it
  - sweep: {pan_arm: left, squeegee_arm: right, pan: induction_pan, squeegee: squeegee,
            into: cooktop.sweep_end, strokes: 3, stroke_length: 10 cm, press_force: 2 N}
    timeout: 60 s
  - parallel:
      waist: keep
      right:
        - move: {arm: right, to: cooktop.squeegee_wait}
    name: squeegee up off the pan
  - parallel:
      waist: keep
      left:
        - tool_change: {arm: left, tool: none, at: cooktop.pan_mount}
        - move: {arm: left, pose: ready}
    name: pan back on the cooktop
  - parallel:
      waist: keep
      right:
        - move: {arm: right, pose: ready}
    name: squeegee in front of the chest
  - parallel:
      right:
        - use: motions/park_tool.yaml
          with: {arm: right, tool: squeegee, at: tool_rack.squeegee}
        - move: {arm: right, pose: ready}
    name: squeegee back on the rack
