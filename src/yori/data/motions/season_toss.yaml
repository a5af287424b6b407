# yaml-language-server: $schema=../../schemas/json/motion.schema.json
yori: 1
kind: motion
name: season_toss
description: Hold a container under the spice dispenser, dose a spice, then toss compliantly.
params:
  arm: {description: "Arm holding the container (compliant while tossing)."}
  container: {description: "Held basket, pan or pot."}
  spice: {description: "Spice module (salt, black_pepper, paprika, chili_powder, ...)."}
  amount: {default: 2 g, description: "Mass to dispense."}
  amplitude: {default: 2 cm, description: "Toss half stroke."}
  frequency: {default: 1.5 Hz, description: "Toss frequency."}
  cycles: {default: 5, description: "Toss periods."}
steps:
  - transport: {arm: "${arm}", object: "${container}", to: spice_dispenser.outlet}
  - dispense: {dispenser: spice_dispenser, spice: "${spice}", amount: "${amount}",
               arm: "${arm}", container: "${container}", at: spice_dispenser.outlet}
    timeout: 30 s
  - toss: {arm: "${arm}", object: "${container}", amplitude: "${amplitude}",
           frequency: "${frequency}", cycles: "${cycles}", stiffness: soft}
    name: toss ${container} (compliant)
