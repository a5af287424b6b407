# Negative test: 6 kg carried by the left arm is over the wrist's continuous (15 s) rating.
yori: 1
kind: recipe
name: heavy_transport
kitchen: kitchens/yori_cell.yaml
steps:
  - grasp: {arm: left, object: steak}
  - transport: {arm: left, object: steak, to: induction_pan, payload: 6 kg}
