#set controller..k1=2
#set =3
#set plant.torch=[1
base: base/paper.yaml
name: override-malformed
controller: {law: fixed-torch}
