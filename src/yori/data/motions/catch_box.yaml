# yaml-language-server: $schema=../../schemas/json/motion.schema.json
yori: 1
kind: motion
name: catch_box
description: Catch a thrown box with a compliant arm, hold it, and put it on the trolley.
params:
  arm: {default: right, description: "Catching arm (bare gripper)."}
  box: {default: box, description: "The box."}
  zone: {default: trolley.box, description: "Centre of the catch envelope."}
  put: {default: trolley.box, description: "Where to put the caught box."}
steps:
  - move: {arm: "${arm}", pose: ready}
  - receive: {arm: "${arm}", object: "${box}", catch_zone: "${zone}", radius: 20 cm,
              policy: mpc, hold: 1 s, timeout: 10 s}
    on_failure:
      - move: {arm: "${arm}", pose: home}
  - release: {arm: "${arm}", object: "${box}", at: "${put}"}
