# Negative recipe of the physics level: moving the tool point straight to the fryer's basket
# mount drives the tool changer into the vat's front wall, an unplanned contact (P004, line 8).
yori: 1
kind: recipe
name: forearm_contact
kitchen: kitchens/yori_cell.yaml
steps:
  - move: {arm: left, to: deep_fryer.basket_mount}
  - wait: {duration: 0.3 s}
