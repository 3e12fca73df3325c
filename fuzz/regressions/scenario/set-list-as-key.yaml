name: x
#set sea={[a]: 1}
