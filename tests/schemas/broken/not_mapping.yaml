# expect: L010 2:1
- transport
- toss
