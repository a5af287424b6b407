# expect: L004 1:1
